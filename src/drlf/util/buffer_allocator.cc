#include "drlf/util/buffer_allocator.h"

#include <cstdint>
#include <cstdlib>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#ifndef DRLF_SYSTEM_BUFFER_ALLOCATOR
#include <tbb/scalable_allocator.h>
#endif

namespace drlf {
namespace {

constexpr size_t kHugePage = size_t{2} << 20;

// DRLF_HUGE_PAGES=0 in the environment turns the advice off (to compare, or where huge pages
// misbehave); read once.
bool HugePagesWanted() {
  static const bool wanted = [] {
    const char* e = std::getenv("DRLF_HUGE_PAGES");
    return !(e && e[0] == '0' && e[1] == '\0');
  }();
  return wanted;
}

// Advises the whole 2 MiB pages inside [p, p + bytes) as huge pages (p is 2 MiB aligned).
void AdviseHuge([[maybe_unused]] void* p, [[maybe_unused]] size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const size_t whole = bytes / kHugePage * kHugePage;
  if (whole > 0) madvise(p, whole, MADV_HUGEPAGE);  // advice only: failure changes nothing
#endif
}

}  // namespace

void* AllocateBufferBytes(size_t bytes) noexcept {
  const bool huge = bytes >= kHugePageMinBytes && HugePagesWanted();
  const size_t align = huge ? kHugePage : 64;
#ifndef DRLF_SYSTEM_BUFFER_ALLOCATOR
  void* p = scalable_aligned_malloc(bytes == 0 ? 1 : bytes, align);
#else
  void* p = nullptr;
  if (posix_memalign(&p, align, bytes == 0 ? 1 : bytes) != 0) p = nullptr;
#endif
  if (p && huge) AdviseHuge(p, bytes);
  return p;
}

void FreeBufferBytes(void* p) noexcept {
  if (!p) return;
#ifndef DRLF_SYSTEM_BUFFER_ALLOCATOR
  scalable_aligned_free(p);
#else
  std::free(p);
#endif
}

}  // namespace drlf
