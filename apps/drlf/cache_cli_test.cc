// A light field larger than the memory the process may use still renders (issue 5, "big data";
// docs/performance.md): `drlf render` of a memory-mapped .drlfcache runs inside a memory cgroup
// whose limit is well under the size of the cache, the kernel has to evict views while the
// coherent renderer pages each one in once, and the image equals the unconstrained render.
// Needs a writable memory cgroup (root with cgroup v1 or v2), else the test skips, saying so.

#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "drlf/lightfield/cache.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;

// A counter file's number; 0 for an empty or missing file.
int64_t ReadCount(const fs::path& p) {
  const std::string text = testing::ReadTextFile(p);
  return text.empty() ? 0 : std::stoll(text);
}

bool WriteText(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  out.close();
  return static_cast<bool>(out);
}

// A memory cgroup of our own with a hard limit, removed on destruction; cgroup v1
// (/sys/fs/cgroup/memory) or v2 (/sys/fs/cgroup with the memory controller).
class MemoryCgroup {
 public:
  static std::optional<MemoryCgroup> Make(int64_t limit_bytes) {
    const std::string name = "drlf-test-" + std::to_string(::getpid());
    for (const bool v2 : {false, true}) {
      const fs::path root = v2 ? fs::path("/sys/fs/cgroup") : fs::path("/sys/fs/cgroup/memory");
      if (v2 &&
          testing::ReadTextFile(root / "cgroup.controllers").find("memory") == std::string::npos)
        continue;
      if (!v2 && !fs::exists(root / "memory.limit_in_bytes")) continue;
      std::error_code ec;
      const fs::path dir = root / name;
      if (!fs::create_directory(dir, ec)) continue;
      MemoryCgroup g(dir, v2);
      if (!WriteText(dir / (v2 ? "memory.max" : "memory.limit_in_bytes"),
                     std::to_string(limit_bytes)))
        continue;  // g's destructor removes the folder
      if (v2) WriteText(dir / "memory.swap.max", "0");
      return g;
    }
    return std::nullopt;
  }
  MemoryCgroup(MemoryCgroup&& o) noexcept : dir_(std::move(o.dir_)), v2_(o.v2_) { o.dir_.clear(); }
  MemoryCgroup(const MemoryCgroup&) = delete;
  ~MemoryCgroup() {
    std::error_code ec;
    if (!dir_.empty()) fs::remove(dir_, ec);  // rmdir of an empty cgroup
  }
  const fs::path& dir() const { return dir_; }
  // Times the group's usage hit its limit (v1 memory.failcnt; v2 the "max" events).
  int64_t TimesAtLimit() const {
    if (!v2_) return ReadCount(dir_ / "memory.failcnt");
    std::istringstream events(testing::ReadTextFile(dir_ / "memory.events"));
    std::string key;
    int64_t value = 0;
    while (events >> key >> value)
      if (key == "max") return value;
    return 0;
  }
  // Peak usage in bytes (v1 only; -1 where the kernel does not say).
  int64_t PeakBytes() const {
    if (!v2_) return ReadCount(dir_ / "memory.max_usage_in_bytes");
    return fs::exists(dir_ / "memory.peak") ? ReadCount(dir_ / "memory.peak") : -1;
  }

 private:
  MemoryCgroup(fs::path dir, bool v2) : dir_(std::move(dir)), v2_(v2) {}
  fs::path dir_;
  bool v2_ = false;
};

// Whether this binary (and so the drlf binary of the same build) runs under AddressSanitizer.
constexpr bool kUnderAddressSanitizer =
#if defined(__SANITIZE_ADDRESS__)
    true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    true;
#else
    false;
#endif
#else
    false;
#endif

TEST(CacheCli, LightFieldLargerThanTheMemoryLimitStillRenders) {
  // AddressSanitizer's shadow memory, quarantine and redzones alone exceed the limit: the sanitizer
  // build checks this command's memory errors elsewhere (every other render test), not its
  // footprint.
  if (kUnderAddressSanitizer)
    GTEST_SKIP() << "under AddressSanitizer (its own memory exceeds the 80 MiB limit)";
  constexpr int64_t kLimit = 80ll << 20;  // 80 MiB for the whole process, file pages included
  std::optional<MemoryCgroup> group = MemoryCgroup::Make(kLimit);
  if (!group)
    GTEST_SKIP() << "no writable memory cgroup here (needs root and /sys/fs/cgroup/memory or "
                    "cgroup v2 with the memory controller)";
  const testing::TempDir dir;
  // 16 x 16 views of 480 x 360 RGB: 133 MB of pixels, 1.6x the limit; about 45 MB of the limit
  // go to the process itself (libraries, heap, output), so the views have about 35 MB.
  const LightField lf = MakeNoiseLightField(16, 16, 480, 360);
  int64_t bytes = 0;
  for (size_t i = 0; i < lf.size(); ++i) bytes += lf.camera(i).image.size_bytes();
  ASSERT_GT(bytes, kLimit * 3 / 2);
  const fs::path cache = dir.path() / "big.drlfcache";
  WriteLightFieldCache(lf, cache);
  ASSERT_GT(fs::file_size(cache), static_cast<uintmax_t>(bytes));

  const std::string render =
      " render big.drlfcache --focus-disparity 0.37 --aperture box --aperture-size 16 "
      "--size 320x240 -o ";
  // The unconstrained render first; then drop the file's pages so that the constrained process
  // has to read (and be charged for) every view itself.
  auto t0 = std::chrono::steady_clock::now();
  testing::CommandResult r = testing::RunCommand(dir.path(), DRLF_CLI_BINARY, render + "free.png");
  const double free_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.status, 0) << r.err;
  {
    const int fd = ::open(cache.c_str(), O_RDONLY);
    ASSERT_GE(fd, 0);
    ::fdatasync(fd);
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    ::close(fd);
  }
  const std::string procs = (group->dir() / "cgroup.procs").string();
  t0 = std::chrono::steady_clock::now();
  r = testing::RunCommand(
      dir.path(), "/bin/sh",
      "-c 'echo $$ > " + procs + " && exec " + DRLF_CLI_BINARY + render + "limited.png'");
  const double limited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.status, 0) << r.err;
  std::printf(
      "cache %.0f MB, limit %.0f MB: limit reached %lld times, peak %.1f MB; the command took "
      "%.2f s limited (views read from disk), %.2f s free (views in the page cache)\n",
      bytes / 1e6, kLimit / 1e6, static_cast<long long>(group->TimesAtLimit()),
      group->PeakBytes() / 1e6, limited_s, free_s);
  // The kernel had to evict pages: the process could not keep the light field resident; and the
  // cache saw that it would not fit and read it page by page (cache.cc).
  EXPECT_GT(group->TimesAtLimit(), 0);
  EXPECT_NE(r.err.find("without read-ahead"), std::string::npos) << r.err;
  EXPECT_EQ(testing::MaxCodeDifference(dir.path() / "free.png", dir.path() / "limited.png"), 0);
}

}  // namespace
}  // namespace drlf
