// Tests for the tools' large-block allocator, called directly (not through operator new) so that the
// sanitizer build checks it too: sizes, alignment, reuse of table slots, the table-full fallback,
// overflowing sizes and the grow-and-copy pattern of vectors and file reads.
#include "tools/common/large_allocations.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <malloc.h>

namespace anim::tools {
namespace {

using Blocks = LargeBlocks;

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

// Writes a position-dependent pattern over [0, size) and checks it: every byte must be usable.
void fill(void* p, std::size_t size, std::uint8_t seed) {
  auto* b = static_cast<std::uint8_t*>(p);
  for (std::size_t i = 0; i < size; ++i) b[i] = static_cast<std::uint8_t>(i * 31 + seed);
}
bool holds_pattern(const void* p, std::size_t size, std::uint8_t seed) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  for (std::size_t i = 0; i < size; ++i)
    if (b[i] != static_cast<std::uint8_t>(i * 31 + seed)) return false;
  return true;
}

TEST(LargeBlocks, SmallBlocksComeFromMallocAligned) {
  auto blocks = std::make_unique<Blocks>();
  for (std::size_t size : {std::size_t{1}, std::size_t{24}, std::size_t{4096}, Blocks::kLargeBlock - 1}) {
    void* p = blocks->allocate(size);
    ASSERT_NE(p, nullptr) << size;
    EXPECT_EQ(address(p) % alignof(std::max_align_t), 0u) << size;
    EXPECT_EQ(blocks->large_length(p), 0u) << size;
    EXPECT_EQ(blocks->live_large_blocks(), 0u) << size;
    fill(p, size, 7);
    EXPECT_TRUE(holds_pattern(p, size, 7));
    blocks->release(p);
  }
}

TEST(LargeBlocks, ZeroBytesGiveDistinctPointers) {
  auto blocks = std::make_unique<Blocks>();
  void* a = blocks->allocate(0);
  void* b = blocks->allocate(0);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_NE(a, b);
  blocks->release(a);
  blocks->release(b);
  blocks->release(nullptr);  // ignored, as delete nullptr is
  EXPECT_EQ(blocks->live_large_blocks(), 0u);
}

TEST(LargeBlocks, LargeBlocksAreHugePageAlignedWholePages) {
  auto blocks = std::make_unique<Blocks>();
  const std::size_t sizes[] = {Blocks::kLargeBlock, Blocks::kHugePage, Blocks::kHugePage + 1, 5 * 1000 * 1000 + 17};
  for (std::size_t size : sizes) {
    void* p = blocks->allocate(size);
    ASSERT_NE(p, nullptr) << size;
    EXPECT_EQ(address(p) % Blocks::kHugePage, 0u) << size;
    const std::size_t length = blocks->large_length(p);
    EXPECT_GE(length, size);
    EXPECT_EQ(length % Blocks::kHugePage, 0u) << size;
    EXPECT_LT(length - size, Blocks::kHugePage) << size;
    EXPECT_EQ(blocks->live_large_blocks(), 1u);
    fill(p, size, 3);
    EXPECT_TRUE(holds_pattern(p, size, 3));
    blocks->release(p);
    EXPECT_EQ(blocks->live_large_blocks(), 0u) << size;
    EXPECT_EQ(blocks->large_length(p), 0u) << size;
  }
}

TEST(LargeBlocks, FreeLargeRefusesWhatItDidNotMap) {
  auto blocks = std::make_unique<Blocks>();
  auto other = std::make_unique<Blocks>();
  void* small = blocks->allocate(64);
  void* large = blocks->allocate(Blocks::kLargeBlock);
  void* foreign = other->allocate(Blocks::kLargeBlock);
  ASSERT_NE(blocks->large_length(large), 0u);
  ASSERT_NE(other->large_length(foreign), 0u);
  EXPECT_FALSE(blocks->free_large(small));
  EXPECT_FALSE(blocks->free_large(static_cast<char*>(large) + 4096));  // inside, not the start
  EXPECT_FALSE(blocks->free_large(foreign));                           // huge-page aligned but another table's block
  EXPECT_EQ(blocks->live_large_blocks(), 1u);
  EXPECT_EQ(other->live_large_blocks(), 1u);
  blocks->release(small);
  blocks->release(large);
  other->release(foreign);
  EXPECT_EQ(blocks->live_large_blocks(), 0u);
  EXPECT_EQ(other->live_large_blocks(), 0u);
}

TEST(LargeBlocks, FullTableFallsBackToMallocAndSlotsAreReused) {
  auto blocks = std::make_unique<Blocks>();
  std::vector<void*> held;
  for (std::size_t i = 0; i < Blocks::kTableSize; ++i) {
    held.push_back(blocks->allocate(Blocks::kLargeBlock));
    ASSERT_NE(blocks->large_length(held.back()), 0u) << i;
  }
  EXPECT_EQ(blocks->live_large_blocks(), Blocks::kTableSize);
  EXPECT_EQ(blocks->allocate_large(Blocks::kLargeBlock), nullptr);
  EXPECT_EQ(blocks->live_large_blocks(), Blocks::kTableSize);  // the refused mapping was undone

  void* fallback = blocks->allocate(Blocks::kLargeBlock + 100);
  ASSERT_NE(fallback, nullptr);
  EXPECT_EQ(blocks->large_length(fallback), 0u);
  fill(fallback, Blocks::kLargeBlock + 100, 9);
  EXPECT_TRUE(holds_pattern(fallback, Blocks::kLargeBlock + 100, 9));
  blocks->release(fallback);  // must go to free(), not munmap

  // One slot freed in the middle is the next one taken.
  blocks->release(held[10]);
  held[10] = blocks->allocate(Blocks::kHugePage);
  EXPECT_NE(blocks->large_length(held[10]), 0u);
  EXPECT_EQ(blocks->live_large_blocks(), Blocks::kTableSize);

  for (void* p : held) blocks->release(p);
  EXPECT_EQ(blocks->live_large_blocks(), 0u);
  for (std::size_t i = 0; i < Blocks::kTableSize; ++i) held[i] = blocks->allocate(Blocks::kLargeBlock);
  EXPECT_EQ(blocks->live_large_blocks(), Blocks::kTableSize);
  for (void* p : held) blocks->release(p);
  EXPECT_EQ(blocks->live_large_blocks(), 0u);
}

TEST(LargeBlocks, SizesThatWouldWrapAreRefused) {
  auto blocks = std::make_unique<Blocks>();
  constexpr std::size_t kMax = std::numeric_limits<std::size_t>::max();
  // Rounding these up to huge pages wraps past zero; they must not map a small block.
  EXPECT_EQ(blocks->allocate_large(kMax), nullptr);
  EXPECT_EQ(blocks->allocate_large(kMax - Blocks::kHugePage), nullptr);
  EXPECT_EQ(blocks->allocate_large(kMax - 2 * Blocks::kHugePage + 1), nullptr);
  // Representable but more than the address space: mmap fails.
  EXPECT_EQ(blocks->allocate_large(kMax / 2), nullptr);
  EXPECT_EQ(blocks->live_large_blocks(), 0u);
}

// std::vector<uint8_t> growth and the tools' file reads: a buffer doubled from 1 KiB to 16 MiB, the
// old contents copied into each new block, crossing the small/large boundary on the way.
TEST(LargeBlocks, GrowAndCopyKeepsContents) {
  auto blocks = std::make_unique<Blocks>();
  std::size_t size = 1024;
  void* p = blocks->allocate(size);
  fill(p, size, 1);
  while (size < (std::size_t{16} << 20)) {
    const std::size_t bigger = size * 2;
    void* q = blocks->allocate(bigger);
    ASSERT_NE(q, nullptr);
    std::memcpy(q, p, size);
    blocks->release(p);
    ASSERT_TRUE(holds_pattern(q, size, 1)) << bigger;
    fill(q, bigger, 1);
    p = q;
    size = bigger;
    EXPECT_EQ(blocks->live_large_blocks(), size >= Blocks::kLargeBlock ? 1u : 0u) << size;
  }
  blocks->release(p);
  EXPECT_EQ(blocks->live_large_blocks(), 0u);
}

// The table is shared by the threads of bake-skin: concurrent allocate/release keep it consistent.
TEST(LargeBlocks, ConcurrentUseKeepsTheTableConsistent) {
  auto blocks = std::make_unique<Blocks>();
  auto work = [&blocks](std::uint8_t seed) {
    for (int i = 0; i < 200; ++i) {
      const std::size_t size = Blocks::kLargeBlock + static_cast<std::size_t>(i) * 4096;
      void* p = blocks->allocate(size);
      ASSERT_NE(p, nullptr);
      static_cast<std::uint8_t*>(p)[0] = seed;
      static_cast<std::uint8_t*>(p)[size - 1] = seed;
      ASSERT_EQ(static_cast<std::uint8_t*>(p)[0], seed);
      ASSERT_EQ(static_cast<std::uint8_t*>(p)[size - 1], seed);
      blocks->release(p);
    }
  };
  std::thread a(work, std::uint8_t{1});
  std::thread b(work, std::uint8_t{2});
  a.join();
  b.join();
  EXPECT_EQ(blocks->live_large_blocks(), 0u);
}

// AddressSanitizer replaces glibc's malloc (mallinfo2 then reads zeros): GCC says so with
// __SANITIZE_ADDRESS__, clang before 16 only through __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define ANIM_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ANIM_TEST_ASAN 1
#endif
#endif

TEST(ReserveHeap, AdvisesWholeHugePagesOfWhatItReservesAndLeavesThemFree) {
  const std::size_t bytes = kMaxHeapReserve;
  const std::size_t advised = reserve_heap(bytes);
  EXPECT_LE(advised, bytes);
  EXPECT_EQ(advised % Blocks::kHugePage, 0u);
#if !defined(ANIM_TEST_ASAN) && defined(__GLIBC__)
  // All but the partial huge pages at either end, given back to the heap and kept there (free()
  // does not trim it): small allocations are carved from it.
  EXPECT_GE(advised, bytes - 2 * Blocks::kHugePage);
  EXPECT_GE(::mallinfo2().fordblks, advised);
#endif
  std::vector<std::unique_ptr<char[]>> small;
  for (int i = 0; i < 1000; ++i) small.emplace_back(new char[100]());
  EXPECT_EQ(small.back()[99], 0);
}

TEST(ReserveHeap, RefusesMoreThanItsMost) { EXPECT_EQ(reserve_heap(kMaxHeapReserve + 1), 0u); }

}  // namespace
}  // namespace anim::tools
