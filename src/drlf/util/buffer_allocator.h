#pragma once
// The allocator of drlf's large pixel buffers (images, the plane sweep's copies of the views, the
// depth cost volumes): oneTBB's scalable allocator, which keeps freed large blocks for reuse, and
// transparent huge pages for blocks of kHugePageMinBytes or more. A renderer or a sweep allocates
// its output and scratch images anew on every call, and a fresh 4 KiB page costs the kernel a
// fault: on the project's 2-core VM a first write of 84 MiB (a 512x512x80 cost volume) took
// 220 ms in 4 KiB pages and 7 ms in 2 MiB pages (docs/performance.md). Blocks of that size are
// aligned to 2 MiB and advised MADV_HUGEPAGE (Linux, where the kernel's transparent huge pages are
// "always" or "madvise"; elsewhere the advice is a no-op). DRLF_HUGE_PAGES=0 turns it off.
// Under AddressSanitizer the standard allocator, which the sanitizer instruments.

#include <cstddef>
#include <memory>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define DRLF_SYSTEM_BUFFER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DRLF_SYSTEM_BUFFER_ALLOCATOR 1
#endif
#endif

namespace drlf {

// Blocks at least this large are aligned to 2 MiB and advised as huge pages.
inline constexpr size_t kHugePageMinBytes = size_t{4} << 20;

// bytes of uninitialised storage (64-byte aligned at least); nullptr when out of memory.
void* AllocateBufferBytes(size_t bytes) noexcept;
// Frees what AllocateBufferBytes returned (nullptr is ignored).
void FreeBufferBytes(void* p) noexcept;

template <typename T>
struct BufferAllocator {
  using value_type = T;
  BufferAllocator() noexcept = default;
  template <typename U>
  BufferAllocator(const BufferAllocator<U>&) noexcept {}  // NOLINT: rebinding
  T* allocate(size_t n) {
    if (n > static_cast<size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    void* p = AllocateBufferBytes(n * sizeof(T));
    if (!p && n > 0) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t) noexcept { FreeBufferBytes(p); }
  template <typename U>
  bool operator==(const BufferAllocator<U>&) const noexcept {
    return true;
  }
};

// Frees what AllocateBuffer allocated.
struct BufferFree {
  void operator()(void* p) const { FreeBufferBytes(p); }
};

template <typename T>
using Buffer = std::unique_ptr<T[], BufferFree>;

// n uninitialised values of a trivial type T; throws std::bad_alloc.
template <typename T>
Buffer<T> AllocateBuffer(size_t n) {
  if (n > static_cast<size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
  void* p = AllocateBufferBytes(n * sizeof(T));
  if (!p) throw std::bad_alloc();
  return Buffer<T>(static_cast<T*>(p));
}

}  // namespace drlf
