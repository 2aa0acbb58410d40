// Process-wide allocation policy of the tools: blocks of 256 KiB and more (file bytes, buffers) come
// from mmap'd, 2 MiB-aligned regions marked MADV_HUGEPAGE. On the VMs this project runs on a
// first-touch page fault costs about 10 us, so a 5 MB GLB read and written through 4 KiB pages spent
// more time faulting (about 30 ms) than working; with transparent huge pages it is a few faults.
// Where THP is off, madvise fails harmlessly and the pages are ordinary ones.
// This file is the allocator itself; large_allocations_new.cpp makes it the tools' operator new
// (only when ANIM_LARGE_ALLOCATIONS is ON, never in sanitizer builds: see CMakeLists.txt).
#include "tools/common/large_allocations.h"

#include <malloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <limits>

namespace anim::tools {

void* LargeBlocks::allocate_large(std::size_t size) noexcept {
  // Rounding up to whole huge pages plus one page of slack must not wrap around: a wrapped length
  // would map a block smaller than asked for.
  if (size > std::numeric_limits<std::size_t>::max() - 2 * kHugePage) return nullptr;
  const std::size_t keep = (size + kHugePage - 1) / kHugePage * kHugePage;
  const std::size_t length = keep + kHugePage;
  void* raw = ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  // Trim to a 2 MiB-aligned start so whole huge pages fit.
  const auto addr = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (addr + kHugePage - 1) & ~(kHugePage - 1);
  if (aligned > addr) ::munmap(raw, aligned - addr);
  const std::size_t usable = length - (aligned - addr);
  if (usable > keep) ::munmap(reinterpret_cast<void*>(aligned + keep), usable - keep);
  void* block = reinterpret_cast<void*>(aligned);
  ::madvise(block, keep, MADV_HUGEPAGE);
  for (Region& r : regions_) {
    void* expected = nullptr;
    if (r.start.compare_exchange_strong(expected, block)) {
      r.length = keep;
      return block;
    }
  }
  ::munmap(block, keep);
  return nullptr;
}

bool LargeBlocks::free_large(void* p) noexcept {
  // Large blocks start on a huge-page boundary; anything else came from malloc (checked first: every
  // delete of the process passes here).
  if ((reinterpret_cast<std::uintptr_t>(p) & (kHugePage - 1)) != 0) return false;
  for (Region& r : regions_) {
    if (r.start.load() != p) continue;
    // Release the slot before unmapping: once p is unmapped, another thread's mmap may return the
    // same address and register it in another slot, and a stale entry here would then be found
    // (and unmapped) by that block's release, leaving its own entry behind.
    const std::size_t length = r.length;
    void* expected = p;
    if (!r.start.compare_exchange_strong(expected, nullptr)) continue;
    ::munmap(p, length);
    return true;
  }
  return false;
}

void* LargeBlocks::allocate(std::size_t size) noexcept {
  if (size >= kLargeBlock)
    if (void* p = allocate_large(size)) return p;
  return std::malloc(size == 0 ? 1 : size);
}

void LargeBlocks::release(void* p) noexcept {
  if (p != nullptr && !free_large(p)) std::free(p);
}

std::size_t LargeBlocks::live_large_blocks() const noexcept {
  std::size_t n = 0;
  for (const Region& r : regions_) n += r.start.load() != nullptr ? 1 : 0;
  return n;
}

std::size_t LargeBlocks::large_length(const void* p) const noexcept {
  if (p == nullptr) return 0;
  for (const Region& r : regions_)
    if (r.start.load() == p) return r.length;
  return 0;
}

namespace {
void* g_heap_spacer = nullptr;  // reserve_heap's spacer, kept for the life of the process
}  // namespace

std::size_t reserve_heap(std::size_t bytes) noexcept {
#if defined(__GLIBC__)
  if (bytes > kMaxHeapReserve) return 0;
  // free() no longer shrinks the heap, and it grows in huge-page steps past the reserve.
  ::mallopt(M_TRIM_THRESHOLD, static_cast<int>(4 * kMaxHeapReserve));
  ::mallopt(M_TOP_PAD, static_cast<int>(LargeBlocks::kHugePage));
  // One block taken from the heap itself (sbrk: the mmap threshold raised while it and the spacer
  // are taken), advised and given back to the heap's top, where the next allocations are carved.
  ::mallopt(M_MMAP_THRESHOLD, static_cast<int>(bytes + LargeBlocks::kHugePage));
  void* block = std::malloc(bytes);
  const auto start = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t first = (start + LargeBlocks::kHugePage - 1) & ~(LargeBlocks::kHugePage - 1);
  const std::uintptr_t end = (start + bytes) & ~(LargeBlocks::kHugePage - 1);
  std::size_t advised = 0;
  if (block != nullptr && end > first && ::madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE) == 0)
    advised = end - first;
  std::free(block);
  // The next allocation starts where the block did: a spacer up to the first advised huge page
  // (never freed, never touched past its header) makes the small allocations start on huge pages
  // instead of faulting in up to 2 MiB of 4 KiB pages first.
  if (advised > 0 && first - start > 4 * sizeof(std::size_t))
    g_heap_spacer = std::malloc(first - start - 2 * sizeof(std::size_t));
  // Blocks of kLargeBlock and more that bypass operator new (C code's malloc) are mapped on their own.
  ::mallopt(M_MMAP_THRESHOLD, static_cast<int>(LargeBlocks::kLargeBlock));
  return advised;
#else
  (void)bytes;
  return 0;
#endif
}

}  // namespace anim::tools
