#pragma once
// Output files that appear whole or not at all. A writer writes to AtomicFile::temp_path(), a
// hidden sibling of the target in the same folder, and Commit() renames it into place; a failure
// (an exception or an early return before Commit) removes the temporary, so no partial output is
// ever left behind. Output folders have StagedFolder (staged_folder.h), which uses the same names.

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace drlf {

// A hidden sibling of `target` in the same folder, unique in this process and among processes:
// ".<stem>.drlf-tmp-<pid>-<n><ext>". The extension is kept, so writers that pick the format from
// the name (OpenImageIO) write the target's format. Every drlf temporary has this form.
// Before the first name in a folder, the temporaries that processes which no longer run left in
// it (killed before they could clean up) are removed (SweepStaleTemporaries).
std::filesystem::path TemporarySibling(const std::filesystem::path& target);

// Removes the drlf temporaries (files or staged folders) in `dir` whose process is gone: the pid
// in the name names no running process. Never touches this process's or a live one's. Returns
// how many it removed.
int SweepStaleTemporaries(const std::filesystem::path& dir);

// For front ends: on SIGINT, SIGTERM or SIGHUP, remove this process's live temporary files (the
// AtomicFiles not yet committed), then die of the signal as before. Staged folders a killed
// process leaves are swept by the next writer in their folder.
void RemoveTemporariesOnInterrupt();

// Throws unless a file can be written at `target`: OutputExistsError when it exists and
// `overwrite` is false; InputError naming it when it is a folder or its folder does not exist.
// Writers call it before their work, so a refusal comes before any time is spent.
void CheckWritable(const std::filesystem::path& target, bool overwrite);

class AtomicFile {
 public:
  // Checks the target (CheckWritable) and picks the temporary name; creates nothing.
  AtomicFile(std::filesystem::path target, bool overwrite);
  ~AtomicFile();  // removes the temporary unless committed
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Where to write; the writer creates the file.
  const std::filesystem::path& temp_path() const { return temp_; }
  // The file as the caller named it, for messages.
  const std::filesystem::path& target() const { return target_; }
  bool overwrite() const { return overwrite_; }

  // A writer's error message with the temporary's name replaced by the target's, for messages
  // from a library that only saw the temporary.
  std::string InTargetTerms(std::string message) const;

  // Renames the temporary into place. Without overwrite an existing target is never replaced,
  // even one that appeared after the constructor's check (OutputExistsError, checked atomically
  // where the file system supports it); InputError naming the target when the temporary was not
  // written or cannot be renamed. On failure the temporary is removed.
  void Commit();

 private:
  std::filesystem::path target_, temp_;
  bool overwrite_ = false;
  bool committed_ = false;
  int slot_ = -1;  // in the table of live temporaries (RemoveTemporariesOnInterrupt)
};

// Commits several files all or nothing as far as the overwrite policy goes: every target is
// checked before the first is renamed, so an OutputExistsError leaves none of them in place.
void CommitAll(std::span<AtomicFile> files);

// Writes `bytes` to `target` through an AtomicFile. InputError naming the target on failure,
// OutputExistsError when it exists and `overwrite` is false.
void WriteFileAtomically(const std::filesystem::path& target, std::string_view bytes,
                         bool overwrite);

}  // namespace drlf
