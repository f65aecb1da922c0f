// SPDX-License-Identifier: Apache-2.0
// The local planning cycle allocates nothing once running: this test binary replaces the global
// operator new to count allocations made on the counting thread while the flag is up, and flies
// the door route (the stage test's) with the aircraft on the reference. Its own binary, so the
// replacement does not touch the other tests.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "box_world.hpp"
#include "flyco/planning/local_planning_stage.hpp"

namespace {
thread_local bool counting = false;
std::atomic<std::uint64_t> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (counting) allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// The replacement new takes its memory from malloc, so free is the matching release; GCC cannot
// see that pairing across the replaced operators.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace flyco::planning {
namespace {

using namespace std::chrono_literals;

TEST(LocalPlanningAllocations, ACycleAllocatesNothingOnceRunning) {
  const test::BoxWorld world(test::wall_with_door(true));
  LocalPlanningStage stage;
  GlobalPath path;
  const GlobalPathPoint points[] = {{3, -1, 2, -0.2F, 0.3F, 0},   {6.5F, 2, 2, -0.3F, 1.2F, 1}, {8, 1.5F, 2.3F, -0.1F, -0.4F, 2},
                                    {12, 0, 2, -0.2F, 0, -1},     {16, 2, 2.5F, -0.4F, 0.8F, 3}, {20, 0, 2, -0.2F, -0.5F, 4}};
  for (const auto& q : points) path.points[path.count++] = q;
  path.cycle = 1;
  LocalState state;
  state.position = {0, 0, 2};
  std::uint64_t during = 0, cycles = 0;
  for (platform::Nanos now{0}; now < 60s && !stage.stats().route_complete; now += 50ms) {
    LocalTrajectory in_use;
    if (stage.output().read(in_use) && in_use.mode == TrajectoryMode::kFollow) {
      state = state_on(sample_trajectory(in_use, 1e-9 * double((now - in_use.t_start).count())));
    }
    const bool warm = now >= 1s;  // the first cycles may size what is sized lazily
    const std::uint64_t before = allocations.load();
    counting = warm;
    const platform::Status status = stage.run_cycle(state, path, world, now);
    counting = false;
    ASSERT_TRUE(status.is_ok()) << status.message();
    if (warm) {
      during += allocations.load() - before;
      ++cycles;
    }
  }
  EXPECT_TRUE(stage.stats().route_complete);
  EXPECT_GT(cycles, 200U);
  EXPECT_EQ(during, 0U) << "allocations in " << cycles << " planning cycles";
}

}  // namespace
}  // namespace flyco::planning
