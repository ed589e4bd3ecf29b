#pragma once
// The allocator of drlf's large pixel buffers (images, the plane sweep's copies of the views):
// oneTBB's scalable allocator, which keeps freed large blocks for reuse. A renderer or a sweep
// allocates its output and scratch images anew on every call, and fresh pages cost the kernel a
// fault each: with the system allocator that was a fifth of a multi-focal score set's time.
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

#ifndef DRLF_SYSTEM_BUFFER_ALLOCATOR
#include <tbb/scalable_allocator.h>
#else
#include <cstdlib>
#endif

namespace drlf {

#ifndef DRLF_SYSTEM_BUFFER_ALLOCATOR
template <typename T>
using BufferAllocator = tbb::scalable_allocator<T>;
#else
template <typename T>
using BufferAllocator = std::allocator<T>;
#endif

// Frees what AllocateBuffer allocated.
struct BufferFree {
  void operator()(void* p) const {
#ifndef DRLF_SYSTEM_BUFFER_ALLOCATOR
    scalable_free(p);
#else
    std::free(p);
#endif
  }
};

template <typename T>
using Buffer = std::unique_ptr<T[], BufferFree>;

// n uninitialised values of a trivial type T; throws std::bad_alloc.
template <typename T>
Buffer<T> AllocateBuffer(size_t n) {
#ifndef DRLF_SYSTEM_BUFFER_ALLOCATOR
  void* p = scalable_malloc(n * sizeof(T));
#else
  void* p = std::malloc(n * sizeof(T));
#endif
  if (!p) throw std::bad_alloc();
  return Buffer<T>(static_cast<T*>(p));
}

}  // namespace drlf
