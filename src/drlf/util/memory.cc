#include "drlf/util/memory.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace drlf {
namespace {

constexpr int64_t kUnknown = std::numeric_limits<int64_t>::max();

// The first number in a file ("max" and unreadable files: kUnknown).
int64_t ReadNumber(const std::string& path) {
  std::ifstream in(path);
  int64_t v = 0;
  return in >> v ? v : kUnknown;
}

// The value of `key` in a "key value" file such as memory.stat; kUnknown if absent.
int64_t ReadKey(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string k;
  int64_t v = 0;
  while (in >> k >> v)
    if (k == key) return v;
  return kUnknown;
}

int64_t MemAvailable() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  int64_t kb = 0;
  std::string unit;
  while (in >> key >> kb) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return kb * 1024;
  }
  return kUnknown;
}

// Limit minus the anonymous memory of this process's memory cgroup (v1 "memory" controller or the
// v2 unified hierarchy): file pages count as free, since the kernel evicts clean ones as needed.
// kUnknown when it has no limit or it cannot be read.
int64_t CgroupHeadroom() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  int64_t best = kUnknown;
  while (std::getline(in, line)) {
    // "ID:controllers:path"; v1 lists "memory" among the controllers, v2 has ID 0 and none.
    const auto a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string controllers = line.substr(a + 1, b - a - 1), path = line.substr(b + 1);
    int64_t limit = kUnknown, usage = kUnknown;
    if (controllers.find("memory") != std::string::npos) {
      const std::string dir = "/sys/fs/cgroup/memory" + path;
      limit = ReadNumber(dir + "/memory.limit_in_bytes");
      usage = ReadKey(dir + "/memory.stat", "total_rss");
    } else if (controllers.empty() && line.rfind("0:", 0) == 0) {
      const std::string dir = "/sys/fs/cgroup" + path;
      limit = ReadNumber(dir + "/memory.max");
      usage = ReadKey(dir + "/memory.stat", "anon");
    } else {
      continue;
    }
    if (limit == kUnknown || usage == kUnknown || limit >= (int64_t{1} << 60)) continue;
    best = std::min(best, std::max<int64_t>(0, limit - usage));
  }
  return best;
}

}  // namespace

int64_t AvailableMemoryBytes() { return std::min(MemAvailable(), CgroupHeadroom()); }

}  // namespace drlf
