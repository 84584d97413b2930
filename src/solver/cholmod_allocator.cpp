#include "solver/cholmod_allocator.h"

#include <SuiteSparse_config.h>
#include <malloc.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <unordered_map>

namespace rbc::solver {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

// The blocks this allocator mapped, with their mapped sizes: anything else came from malloc.
std::mutex registry_mutex;
std::unordered_map<void*, std::size_t>& registry() {
  static std::unordered_map<void*, std::size_t> blocks;
  return blocks;
}

void* map_block(std::size_t size) {
  const std::size_t mapped = (size + kHugePage - 1) / kHugePage * kHugePage;
  // One huge page more, then both ends trimmed to the 2 MB boundaries inside.
  void* raw = mmap(nullptr, mapped + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const auto begin = reinterpret_cast<std::uintptr_t>(raw), end = begin + mapped + kHugePage;
  const std::uintptr_t aligned = (begin + kHugePage - 1) / kHugePage * kHugePage;
  if (aligned > begin) munmap(raw, aligned - begin);
  if (end > aligned + mapped) munmap(reinterpret_cast<void*>(aligned + mapped), end - aligned - mapped);
  void* p = reinterpret_cast<void*>(aligned);
  madvise(p, mapped, MADV_HUGEPAGE);  // advice only: without huge pages the block still works
  const std::lock_guard<std::mutex> lock(registry_mutex);
  registry()[p] = mapped;
  return p;
}

// The mapped size of a block of ours, 0 for any other.
std::size_t mapped_size(void* p) {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  const auto it = registry().find(p);
  return it == registry().end() ? 0 : it->second;
}

void* allocate(std::size_t size) {
  return size >= kHugePage ? map_block(size) : std::malloc(size);
}

void* allocate_zeroed(std::size_t count, std::size_t size) {
  if (size && count > std::numeric_limits<std::size_t>::max() / size) return nullptr;
  return count * size >= kHugePage ? map_block(count * size) : std::calloc(count, size);  // mappings start zero
}

void release(void* p) {
  if (!p) return;
  std::size_t mapped = 0;
  {
    const std::lock_guard<std::mutex> lock(registry_mutex);
    const auto it = registry().find(p);
    if (it != registry().end()) {
      mapped = it->second;
      registry().erase(it);
    }
  }
  if (mapped)
    munmap(p, mapped);
  else
    std::free(p);
}

void* reallocate(void* p, std::size_t size) {
  if (!p) return allocate(size);
  const std::size_t mapped = mapped_size(p);
  if (!mapped && size < kHugePage) return std::realloc(p, size);
  void* q = allocate(size);
  if (!q) return nullptr;  // p stays valid, as realloc promises
  std::memcpy(q, p, std::min(size, mapped ? mapped : malloc_usable_size(p)));
  release(p);
  return q;
}

}  // namespace

void use_huge_pages_for_cholmod() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config_struct& c = SuiteSparse_config;
    if (c.malloc_func != std::malloc || c.calloc_func != std::calloc || c.realloc_func != std::realloc ||
        c.free_func != std::free)
      return;
    c.malloc_func = allocate;
    c.calloc_func = allocate_zeroed;
    c.realloc_func = reallocate;
    c.free_func = release;
  });
}

}  // namespace rbc::solver
