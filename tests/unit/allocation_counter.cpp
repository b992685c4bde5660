#include "allocation_counter.hpp"

#include <LinearMath/btAlignedAllocator.h>

#include <cstdlib>
#include <new>

namespace quakerail::testing {
std::atomic<bool> count_allocations{false};
std::atomic<long> allocations{0};
std::atomic<long> bullet_allocations{0};

namespace {
void* counting_bullet_alloc(size_t size) {
  ++bullet_allocations;
  return std::malloc(size);
}
void bullet_free(void* p) { std::free(p); }
}  // namespace

CountBulletAllocations::CountBulletAllocations() { btAlignedAllocSetCustom(counting_bullet_alloc, bullet_free); }
CountBulletAllocations::~CountBulletAllocations() { btAlignedAllocSetCustom(std::malloc, std::free); }
}  // namespace quakerail::testing

void* operator new(std::size_t size) {
  if (quakerail::testing::count_allocations.load(std::memory_order_relaxed))
    quakerail::testing::allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
// The nothrow forms too (std::stable_sort's temporary buffer uses them): all
// that the deletes below free must come from malloc.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (quakerail::testing::count_allocations.load(std::memory_order_relaxed))
    quakerail::testing::allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size ? size : 1);
}
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // the pair above allocates with malloc
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop
