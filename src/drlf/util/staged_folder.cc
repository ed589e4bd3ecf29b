#include "drlf/util/staged_folder.h"

#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

// Absolute and without a trailing separator, so siblings really sit beside it.
fs::path Normalized(const fs::path& p) {
  fs::path n = fs::absolute(p).lexically_normal();
  if (!n.has_filename() && n.has_parent_path()) n = n.parent_path();
  return n;
}

}  // namespace

void CheckOutputFolder(const fs::path& target, const FolderPolicy& policy) {
  const fs::path dir = Normalized(target);
  std::error_code ec;
  if (!fs::is_directory(dir.parent_path(), ec))
    ThrowInputError("{}: parent folder {} does not exist", target.string(),
                    dir.parent_path().string());
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec))
    ThrowInputError("{}: already exists and is not a folder", target.string());
  if (fs::is_empty(dir, ec)) return;
  if (!policy.overwrite) throw OutputExistsError(target);
  if (!policy.replace_only_if_holds.empty() &&
      !fs::is_regular_file(dir / policy.replace_only_if_holds, ec))
    ThrowInputError("{}: already exists and holds no {}; not replacing it", target.string(),
                    policy.replace_only_if_holds);
}

StagedFolder::StagedFolder(const fs::path& target, FolderPolicy policy)
    : target_(Normalized(target)), shown_(target.string()), policy_(std::move(policy)) {
  CheckOutputFolder(target, policy_);
  staging_ = TemporarySibling(target_);
  std::error_code ec;
  fs::create_directories(staging_, ec);
  if (ec) ThrowInputError("{}: cannot create {}: {}", shown_, staging_.string(), ec.message());
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedFolder::Commit() {
  CheckOutputFolder(shown_, policy_);  // the target may have appeared meanwhile
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    const fs::path old = TemporarySibling(target_);
    fs::rename(target_, old, ec);
    if (ec) ThrowInputError("{}: cannot replace it: {}", shown_, ec.message());
    fs::rename(staging_, target_, ec);
    if (ec) {
      std::error_code restore;
      fs::rename(old, target_, restore);
      ThrowInputError("{}: cannot write it: {}", shown_, ec.message());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_, target_, ec);
    if (ec) ThrowInputError("{}: cannot write it: {}", shown_, ec.message());
  }
  committed_ = true;
}

}  // namespace drlf
