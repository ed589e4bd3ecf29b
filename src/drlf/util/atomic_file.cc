#include "drlf/util/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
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

// The live temporaries, for the interrupt handler: fixed slots it can read without locks or
// allocation (async-signal-safe). A temporary that finds no free slot is still removed by its
// destructor, or by the next writer's sweep after a kill.
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 live
  char path[PATH_MAX];
};
std::array<Slot, 64> live_temporaries;

int Register(const fs::path& p) {
  const std::string& s = p.native();
  if (s.size() >= PATH_MAX) return -1;
  for (size_t i = 0; i < live_temporaries.size(); ++i) {
    int expected = 0;
    if (live_temporaries[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(live_temporaries[i].path, s.c_str(), s.size() + 1);
      live_temporaries[i].state.store(2);
      return static_cast<int>(i);
    }
  }
  return -1;
}

void Unregister(int slot) {
  if (slot >= 0) live_temporaries[static_cast<size_t>(slot)].state.store(0);
}

extern "C" void RemoveTemporariesAndDie(int sig) {
  for (Slot& s : live_temporaries)
    if (s.state.load() == 2) ::unlink(s.path);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// ".<stem>.drlf-tmp-<pid>-<n><ext>": the pid, or 0 when the name is not a drlf temporary.
long TemporaryPid(const std::string& name) {
  if (name.empty() || name[0] != '.') return 0;
  const size_t at = name.rfind(".drlf-tmp-");
  if (at == std::string::npos) return 0;
  long pid = 0;
  size_t i = at + 10;
  for (; i < name.size() && name[i] >= '0' && name[i] <= '9'; ++i) pid = pid * 10 + (name[i] - '0');
  if (i == at + 10 || i >= name.size() || name[i] != '-' || pid <= 0 || pid > INT_MAX) return 0;
  return pid;
}

}  // namespace

int SweepStaleTemporaries(const fs::path& dir) {
  std::error_code ec;
  int removed = 0;
  for (fs::directory_iterator it(dir.empty() ? fs::path(".") : dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    const long pid = TemporaryPid(it->path().filename().string());
    if (pid == 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours
    std::error_code rm;
    if (fs::remove_all(it->path(), rm) > 0 && !rm) ++removed;
  }
  return removed;
}

void RemoveTemporariesOnInterrupt() {
  struct sigaction sa = {};
  sa.sa_handler = RemoveTemporariesAndDie;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

fs::path TemporarySibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  static std::mutex mutex;
  static std::set<fs::path> swept;
  const fs::path dir = target.parent_path();
  {
    const std::lock_guard lock(mutex);
    if (swept.insert(dir).second) SweepStaleTemporaries(dir);
  }
  const fs::path name = target.filename();
  return dir / fmt::format(".{}.drlf-tmp-{}-{}{}", name.stem().string(), ::getpid(), counter++,
                           name.extension().string());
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
  slot_ = Register(temp_);
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : target_(std::move(other.target_)),
      temp_(std::move(other.temp_)),
      overwrite_(other.overwrite_),
      committed_(other.committed_),
      slot_(other.slot_) {
  other.temp_.clear();
  other.committed_ = true;
  other.slot_ = -1;
}

AtomicFile::~AtomicFile() {
  Unregister(slot_);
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
  Unregister(slot_);
  slot_ = -1;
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
