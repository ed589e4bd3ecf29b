#pragma once
// Output folders that appear whole or not at all: everything is written into a hidden sibling
// folder, which Commit() moves into place. A failure (or an exception unwinding past the
// StagedFolder) removes the sibling, so no partial output is ever left behind.

#include <filesystem>
#include <string>

namespace drlf {

struct FolderPolicy {
  bool overwrite = false;  // replace an existing non-empty folder
  // When set, an existing non-empty folder is only replaced if it holds this file (for example
  // "lightfield.json"), so a mistyped path never wipes an unrelated folder.
  std::string replace_only_if_holds;
};

// Throws InputError naming `target` unless it can be written under `policy`: its parent folder
// exists, and it is absent, an empty folder, or a folder the policy allows to replace
// (OutputExistsError for a non-empty folder without policy.overwrite).
void CheckOutputFolder(const std::filesystem::path& target, const FolderPolicy& policy);

class StagedFolder {
 public:
  // Checks the target (CheckOutputFolder) and creates the empty staging folder.
  StagedFolder(const std::filesystem::path& target, FolderPolicy policy);
  ~StagedFolder();  // removes the staging folder unless committed
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  // Where to write.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }

  // Moves the staged folder into place. An existing target is moved aside first and restored if
  // the move fails, so a failure never loses both. Throws InputError.
  void Commit();

 private:
  std::filesystem::path target_, staging_;
  std::string shown_;  // the target as the user gave it, for messages
  FolderPolicy policy_;
  bool committed_ = false;
};

}  // namespace drlf
