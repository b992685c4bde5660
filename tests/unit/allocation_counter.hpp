#pragma once
// Counts heap allocations (global operator new) while enabled, for tests that
// show a code path allocates nothing (the time loop, the FCL queries).
#include <atomic>

namespace quakerail::testing {
extern std::atomic<bool> count_allocations;
extern std::atomic<long> allocations;

/// Bullet allocates through btAlignedAlloc (malloc underneath), which the
/// operator-new counter does not see. While counted, every Bullet allocation
/// adds one to bullet_allocations; the guard puts Bullet's malloc/free back.
extern std::atomic<long> bullet_allocations;
struct CountBulletAllocations {
  CountBulletAllocations();
  ~CountBulletAllocations();
};

/// Allocations made while `f` runs.
template <typename F>
long allocations_during(F&& f) {
  allocations = 0;
  count_allocations = true;
  f();
  count_allocations = false;
  return allocations.load();
}
}  // namespace quakerail::testing
