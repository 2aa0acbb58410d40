// The large-block allocator behind the tools' operator new (see large_allocations.cpp for why), as a
// unit with its own table so that tests can call it directly, also under ASan.
// Invariant: a pointer from allocate() is released by release() of the same LargeBlocks; blocks of
// kLargeBlock bytes and more are kHugePage-aligned mmap regions while the table has room, the rest
// (and large requests once the table is full) come from malloc.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>

namespace anim::tools {

class LargeBlocks {
 public:
  static constexpr std::size_t kLargeBlock = std::size_t{256} << 10;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;
  // Live large blocks; a tool holds a handful at a time.
  static constexpr std::size_t kTableSize = 64;

  constexpr LargeBlocks() = default;
  LargeBlocks(const LargeBlocks&) = delete;
  LargeBlocks& operator=(const LargeBlocks&) = delete;

  // At least `size` bytes (1 for 0), aligned for any fundamental type; nullptr when neither mmap nor
  // malloc can give them (operator new turns that into std::bad_alloc).
  void* allocate(std::size_t size) noexcept;
  // Frees a pointer from allocate() (nullptr is ignored).
  void release(void* p) noexcept;

  // A huge-page-aligned mmap block of at least `size` bytes registered in the table; nullptr when the
  // size cannot be rounded up without overflow, mmap fails or the table is full.
  void* allocate_large(std::size_t size) noexcept;
  // Unmaps `p` and returns true when it is a live large block of this table; false otherwise.
  bool free_large(void* p) noexcept;

  // Large blocks currently mapped, and the mapped length of `p` (0 when `p` is not one): for tests.
  std::size_t live_large_blocks() const noexcept;
  std::size_t large_length(const void* p) const noexcept;

 private:
  struct Region {
    std::atomic<void*> start{nullptr};
    std::size_t length = 0;
  };
  std::array<Region, kTableSize> regions_{};
};

// The small-allocation heap policy of the tools, set once at start (large_allocations_new.cpp): the
// malloc heap is grown at once by `bytes` (virtual memory: nothing is touched), its 2 MiB-aligned
// part advised for transparent huge pages, and kept (trim threshold raised, mmap threshold fixed at
// kLargeBlock) so that the DOM's many small blocks fault in 2 MiB at a time instead of 4 KiB, and
// pages freed by one batch input are reused by the next. Returns the bytes advised (0 when the heap
// could not be grown, the C library is not glibc or `bytes` is over kMaxHeapReserve). Virtual memory
// only: the reserve costs page-table entries as it is touched, nothing before.
std::size_t reserve_heap(std::size_t bytes) noexcept;
// The most reserve_heap takes: the block comes from the heap itself only under glibc's largest
// mmap threshold (32 MiB).
inline constexpr std::size_t kMaxHeapReserve = std::size_t{30} << 20;

}  // namespace anim::tools
