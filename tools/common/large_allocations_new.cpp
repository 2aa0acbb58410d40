// The tools' global operator new and delete, backed by LargeBlocks (large_allocations.cpp). Linked
// into every tool when ANIM_LARGE_ALLOCATIONS is ON; sanitizer builds leave it out on purpose, since
// ASan must own operator new to check the heap (the allocator itself is unit-tested in tests/alloc).
#include <new>

#include "tools/common/large_allocations.h"

namespace {

// Constant-initialised, so it is ready before any static constructor allocates.
constinit anim::tools::LargeBlocks g_blocks;

void* allocate_or_throw(std::size_t size) {
  if (void* p = g_blocks.allocate(size)) return p;
  throw std::bad_alloc();
}

// The heap policy, before main: small allocations fault in huge pages (reserve_heap).
[[maybe_unused]] const std::size_t g_heap_advised = anim::tools::reserve_heap(anim::tools::kMaxHeapReserve);

}  // namespace

void* operator new(std::size_t size) { return allocate_or_throw(size); }
void* operator new[](std::size_t size) { return allocate_or_throw(size); }
void operator delete(void* p) noexcept { g_blocks.release(p); }
void operator delete[](void* p) noexcept { g_blocks.release(p); }
void operator delete(void* p, std::size_t) noexcept { g_blocks.release(p); }
void operator delete[](void* p, std::size_t) noexcept { g_blocks.release(p); }
