#include "drlf/util/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

#include <fmt/format.h>

#include "drlf/util/error.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

void ReplaceAll(std::string& s, const std::string& from, const std::string& to) {
  if (from.empty() || from == to) return;
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

}  // namespace

fs::path TemporarySibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const fs::path name = target.filename();
  return target.parent_path() / fmt::format(".{}.drlf-tmp-{}-{}{}", name.stem().string(),
                                            ::getpid(), counter++, name.extension().string());
}

void CheckWritable(const fs::path& target, bool overwrite) {
  std::error_code ec;
  const fs::path dir = target.parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    if (fs::exists(dir, ec))
      ThrowInputError("{}: {} is not a folder", target.string(), dir.string());
    ThrowInputError("{}: output folder {} does not exist", target.string(), dir.string());
  }
  if (fs::is_directory(target, ec))
    ThrowInputError("{}: is a folder, expected a file name", target.string());
  if (!overwrite && fs::exists(fs::symlink_status(target, ec))) throw OutputExistsError(target);
}

AtomicFile::AtomicFile(fs::path target, bool overwrite)
    : target_(std::move(target)), overwrite_(overwrite) {
  CheckWritable(target_, overwrite_);
  temp_ = TemporarySibling(target_);
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : target_(std::move(other.target_)),
      temp_(std::move(other.temp_)),
      overwrite_(other.overwrite_),
      committed_(other.committed_) {
  other.temp_.clear();
  other.committed_ = true;
}

AtomicFile::~AtomicFile() {
  if (committed_ || temp_.empty()) return;
  std::error_code ec;
  fs::remove(temp_, ec);
}

std::string AtomicFile::InTargetTerms(std::string message) const {
  ReplaceAll(message, temp_.string(), target_.string());
  ReplaceAll(message, temp_.filename().string(), target_.filename().string());
  return message;
}

void AtomicFile::Commit() {
  if (committed_)
    ThrowInvalidArgument("AtomicFile::Commit: {} is committed already", target_.string());
  std::error_code ec;
  const auto fail = [&](const std::string& why) {
    std::error_code ignored;
    fs::remove(temp_, ignored);
    ThrowInputError("{}: cannot write it: {}", target_.string(), why);
  };
  if (!fs::exists(fs::symlink_status(temp_, ec))) fail("nothing was written");
  if (overwrite_) {
    fs::rename(temp_, target_, ec);
    if (ec) fail(ec.message());
  } else {
    // RENAME_NOREPLACE makes the check and the rename one step, so a file that appears between
    // them is never clobbered; file systems without it get the check just before the rename.
    if (::renameat2(AT_FDCWD, temp_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) != 0) {
      const int err = errno;
      if (err == EEXIST) {
        fs::remove(temp_, ec);
        throw OutputExistsError(target_);
      }
      if (err != EINVAL && err != ENOSYS) fail(std::strerror(err));
      if (fs::exists(fs::symlink_status(target_, ec))) {
        fs::remove(temp_, ec);
        throw OutputExistsError(target_);
      }
      fs::rename(temp_, target_, ec);
      if (ec) fail(ec.message());
    }
  }
  committed_ = true;
}

void CommitAll(std::span<AtomicFile> files) {
  std::error_code ec;
  for (const AtomicFile& f : files)
    if (!f.overwrite() && fs::exists(fs::symlink_status(f.target(), ec)))
      throw OutputExistsError(f.target());
  for (AtomicFile& f : files) f.Commit();
}

void WriteFileAtomically(const fs::path& target, std::string_view bytes, bool overwrite) {
  AtomicFile file(target, overwrite);
  {
    std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
    if (!out) ThrowInputError("{}: cannot write it: {}", target.string(), std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) ThrowInputError("{}: cannot write it: write failed (disk full?)", target.string());
  }
  file.Commit();
}

}  // namespace drlf
