// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "flyco/platform/rate_loop.hpp"
#include "flyco/platform/sim_clock.hpp"

namespace flyco::platform {
namespace {

using namespace std::chrono_literals;

// Runs `loop` on its own lockstep participant thread until the driver reaches `horizon`.
template <class Step>
void run_simulated(SimClock& clock, RateLoop& loop, Nanos horizon, Step step) {
  std::atomic<bool> stop{false};
  std::atomic<bool> attached{false};
  std::thread t([&] {
    clock.attach("loop", 1);
    attached = true;
    loop.run(step, stop, loop.period());
    clock.detach();
  });
  while (!attached) std::this_thread::yield();
  clock.advance_to(horizon);
  stop = true;
  clock.shutdown();
  t.join();
}

TEST(RateLoop, PeriodIsExactOnTheSimulatedClock) {
  SimClock clock({.start = 0ns, .charge = ComputeCharge::kFixed, .fixed_charge = 1ms});
  RateLoop loop(clock, 20ms, 5ms);
  std::vector<Nanos> releases;
  // The horizon leaves room for the last step's 1 ms of compute to finish.
  run_simulated(clock, loop, 1005ms, [&](LoopContext& ctx) {
    EXPECT_EQ(ctx.now(), ctx.release());
    releases.push_back(ctx.release());
  });
  ASSERT_EQ(releases.size(), 50U);
  for (std::size_t i = 0; i < releases.size(); ++i) EXPECT_EQ(releases[i], 20ms * (i + 1));
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.cycles, 50U);
  EXPECT_EQ(s.jitter_max_ns, 0);
  EXPECT_EQ(s.exec_max_ns, Nanos{1ms}.count());  // exactly the charged compute
  EXPECT_DOUBLE_EQ(s.exec_mean_ns(), 1e6);
  EXPECT_EQ(s.overruns, 0U);
  EXPECT_EQ(s.over_budget, 0U);
}

TEST(RateLoop, OverrunsSkipMissedReleasesInsteadOfBursting) {
  // 25 ms of compute in a 10 ms period: every step ends 15 ms after the next release, so each
  // overrun skips two releases and the loop runs every 30 ms.
  SimClock clock({.start = 0ns, .charge = ComputeCharge::kFixed, .fixed_charge = 25ms});
  RateLoop loop(clock, 10ms, 8ms);
  std::vector<Nanos> releases;
  run_simulated(clock, loop, 300ms, [&](LoopContext& ctx) { releases.push_back(ctx.release()); });
  ASSERT_GE(releases.size(), 9U);
  for (std::size_t i = 1; i < releases.size(); ++i) EXPECT_EQ(releases[i] - releases[i - 1], 30ms);
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.overruns, s.cycles);
  EXPECT_EQ(s.missed_releases, 2 * s.cycles);
  EXPECT_EQ(s.over_budget, s.cycles);
  EXPECT_EQ(s.exec_max_ns, Nanos{25ms}.count());
}

TEST(RateLoop, StepCanChargeBeforePublishing) {
  SimClock clock({.start = 0ns, .charge = ComputeCharge::kFixed, .fixed_charge = 2ms});
  RateLoop loop(clock, 10ms, 9ms);
  std::vector<Nanos> publish_times;
  run_simulated(clock, loop, 105ms, [&](LoopContext& ctx) {
    ASSERT_TRUE(ctx.charge_compute());
    publish_times.push_back(ctx.now());
  });
  ASSERT_EQ(publish_times.size(), 10U);
  EXPECT_EQ(publish_times[0], 12ms);
  // The loop's own charge after the step adds another fixed cost.
  EXPECT_EQ(loop.stats().exec_max_ns, Nanos{4ms}.count());
}

TEST(RateLoop, PeriodIsBoundedOnTheMonotonicClock) {
  MonotonicClock clock;
  RateLoop loop(clock, 5ms, 5ms);
  std::atomic<bool> stop{false};
  std::vector<Nanos> wakes;
  wakes.reserve(100);
  const Nanos first = clock.now() + 5ms;
  loop.run(
      [&](LoopContext& ctx) {
        wakes.push_back(ctx.now());
        EXPECT_GE(ctx.now(), ctx.release());
        if (wakes.size() == 100) stop = true;
      },
      stop, first);
  ASSERT_EQ(wakes.size(), 100U);
  const LoopStats s = loop.stats();
  // Releases do not drift: the 100th wake is within a loose bound of first + 99 periods (this
  // machine is shared and not real-time; the bench measures the real jitter).
  const Nanos expected_last = first + 99 * 5ms;
  EXPECT_GE(wakes.back(), expected_last);
  EXPECT_LT(wakes.back() - expected_last, 100ms);
  EXPECT_GE(s.jitter_max_ns, 0);
  EXPECT_LT(s.jitter_mean_ns(), 5e6);
  EXPECT_EQ(s.cycles, 100U);
}

}  // namespace
}  // namespace flyco::platform
