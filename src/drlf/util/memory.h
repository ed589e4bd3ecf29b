#pragma once
// How much memory this process may still use: what the kernel reports as available, capped by
// the memory cgroup the process runs in (cgroup v1 or v2), so a renderer can tell whether a
// light field will fit before it pages one in.

#include <cstdint>

namespace drlf {

// min(MemAvailable of /proc/meminfo, the limit of this process's memory cgroup minus its usage),
// in bytes; INT64_MAX when neither can be read (not Linux, no /proc).
int64_t AvailableMemoryBytes();

}  // namespace drlf
