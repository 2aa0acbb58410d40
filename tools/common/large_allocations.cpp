// Process-wide allocation policy of the tools: blocks of 256 KiB and more (file bytes, buffers) come
// from mmap'd, 2 MiB-aligned regions marked MADV_HUGEPAGE. On the VMs this project runs on a
// first-touch page fault costs about 10 us, so a 5 MB GLB read and written through 4 KiB pages spent
// more time faulting (about 30 ms) than working; with transparent huge pages it is a few faults.
// Where THP is off, madvise fails harmlessly and the pages are ordinary ones.
#include <sys/mman.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t kLargeBlock = std::size_t{256} << 10;
constexpr std::size_t kHugePage = std::size_t{2} << 20;

struct Region {
  std::atomic<void*> start{nullptr};
  std::size_t length = 0;
};
// Live large blocks; a tool holds a handful at a time. When the table is full, malloc is used.
std::array<Region, 64> g_regions;

void* allocate_large(std::size_t size) {
  const std::size_t length = (size + kHugePage - 1) / kHugePage * kHugePage + kHugePage;
  void* raw = ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  // Trim to a 2 MiB-aligned start so whole huge pages fit.
  const auto addr = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (addr + kHugePage - 1) & ~(kHugePage - 1);
  if (aligned > addr) ::munmap(raw, aligned - addr);
  const std::size_t usable = length - (aligned - addr);
  const std::size_t keep = (size + kHugePage - 1) / kHugePage * kHugePage;
  if (usable > keep) ::munmap(reinterpret_cast<void*>(aligned + keep), usable - keep);
  void* block = reinterpret_cast<void*>(aligned);
  ::madvise(block, keep, MADV_HUGEPAGE);
  for (Region& r : g_regions) {
    void* expected = nullptr;
    if (r.start.compare_exchange_strong(expected, block)) {
      r.length = keep;
      return block;
    }
  }
  ::munmap(block, keep);
  return nullptr;
}

bool free_large(void* p) {
  // Large blocks start on a huge-page boundary; anything else came from malloc (checked first: every
  // delete of the process passes here).
  if ((reinterpret_cast<std::uintptr_t>(p) & (kHugePage - 1)) != 0) return false;
  for (Region& r : g_regions) {
    if (r.start.load() == p) {
      ::munmap(p, r.length);
      r.start.store(nullptr);
      return true;
    }
  }
  return false;
}

void* allocate(std::size_t size) {
  if (size >= kLargeBlock)
    if (void* p = allocate_large(size)) return p;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void release(void* p) noexcept {
  if (p != nullptr && !free_large(p)) std::free(p);
}

}  // namespace

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
