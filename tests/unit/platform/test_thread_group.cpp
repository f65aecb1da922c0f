// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>
#include <sched.h>

#include <atomic>
#include <thread>

#include "flyco/platform/rate_loop.hpp"
#include "flyco/platform/thread_group.hpp"

namespace flyco::platform {
namespace {

using namespace std::chrono_literals;

// Two threads written for an 8-core Orin, folded onto this host.
constexpr ThreadSpec kFast{"tg-fast", SchedPolicy::kFifo, 30, CpuSet::of({5}), 10ms, "", 64 * 1024, 1ms};
constexpr ThreadSpec kSlow{"tg-slow", SchedPolicy::kFifo, 20, CpuSet::of({2, 3}), 50ms, "", 64 * 1024, 5ms};

TEST(ThreadGroup, AppliesEveryThreadsSchedulingBeforeAnyBodyRuns) {
  if (!fifo_permitted()) GTEST_SKIP() << "SCHED_FIFO not permitted here";
  ThreadGroup group({.realtime = true, .fold_cpus = true, .lockstep = nullptr});
  std::atomic<int> bodies{0};
  AppliedScheduling seen_fast, seen_slow;
  group.add(kFast, [&](const std::atomic<bool>&) {
    seen_fast = read_scheduling();
    ++bodies;
  });
  group.add(kSlow, [&](const std::atomic<bool>&) {
    seen_slow = read_scheduling();
    ++bodies;
  });
  const Status s = group.start();
  ASSERT_TRUE(s) << s.message();
  group.join();
  EXPECT_EQ(bodies.load(), 2);
  const int n = online_cpus().highest() + 1;
  EXPECT_EQ(seen_fast.os_policy, SCHED_FIFO);
  EXPECT_EQ(seen_fast.priority, 30);
  EXPECT_EQ(seen_fast.cpus, fold_cpus(kFast.cpus, n));
  EXPECT_EQ(seen_slow.priority, 20);
  EXPECT_EQ(seen_slow.cpus, fold_cpus(kSlow.cpus, n));
  ASSERT_EQ(group.threads().size(), 2U);
  EXPECT_EQ(group.threads()[0].applied.priority, 30);
  EXPECT_NE(group.threads()[0].applied.tid, group.threads()[1].applied.tid);
}

TEST(ThreadGroup, OneThreadThatCannotBeConfiguredStopsThemAll) {
  ThreadGroup group({.realtime = true, .fold_cpus = false, .lockstep = nullptr});
  std::atomic<int> bodies{0};
  constexpr ThreadSpec kImpossible{"tg-cpu63", SchedPolicy::kOther, 0, CpuSet::of({63}), 10ms, "",
                                   64 * 1024, 1ms};
  constexpr ThreadSpec kFine{"tg-fine", SchedPolicy::kOther, 0, CpuSet::of({0}), 10ms, "",
                             64 * 1024, 1ms};
  group.add(kFine, [&](const std::atomic<bool>&) { ++bodies; });
  group.add(kImpossible, [&](const std::atomic<bool>&) { ++bodies; });
  const Status s = group.start();
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("tg-cpu63"), std::string::npos) << s.message();
  EXPECT_EQ(s.message().find("tg-fine"), std::string::npos) << s.message();
  EXPECT_EQ(bodies.load(), 0) << "no body may start when any thread failed";
}

TEST(ThreadGroup, WithoutRealtimeThreadsKeepTheDefaultPolicy) {
  ThreadGroup group({.realtime = false, .fold_cpus = false, .lockstep = nullptr});
  AppliedScheduling seen;
  group.add(kFast, [&](const std::atomic<bool>&) { seen = read_scheduling(); });
  ASSERT_TRUE(group.start());
  group.join();
  EXPECT_EQ(seen.os_policy, SCHED_OTHER);
  EXPECT_EQ(seen.priority, 0);
}

TEST(ThreadGroup, PeriodicThreadsJoinTheLockstepClockBeforeTimeMoves) {
  SimClock clock({.start = 0ns, .charge = ComputeCharge::kNone});
  ThreadGroup group({.realtime = false, .fold_cpus = false, .lockstep = &clock});
  RateLoop fast(clock, kFast.period, kFast.budget);
  RateLoop slow(clock, kSlow.period, kSlow.budget);
  group.add(kFast, [&](const std::atomic<bool>& stop) { fast.run([](LoopContext&) {}, stop); });
  group.add(kSlow, [&](const std::atomic<bool>& stop) { slow.run([](LoopContext&) {}, stop); });
  ASSERT_TRUE(group.start());
  EXPECT_EQ(clock.participant_count(), 2U);
  clock.advance_to(1s);
  group.request_stop();
  clock.shutdown();
  group.join();
  EXPECT_EQ(fast.stats().cycles, 100U);
  EXPECT_EQ(slow.stats().cycles, 20U);
  EXPECT_EQ(clock.participant_count(), 0U);
}

}  // namespace
}  // namespace flyco::platform

namespace flyco::platform {
namespace {

// Equal priorities and equal periods: the table's order decides who runs first, every time,
// whichever thread the OS starts first.
TEST(ThreadGroup, LockstepTiesFollowTheTableOrder) {
  for (int repeat = 0; repeat < 10; ++repeat) {
    SimClock clock({.start = 0ns, .charge = ComputeCharge::kNone});
    ThreadGroup group({.realtime = false, .fold_cpus = false, .lockstep = &clock});
    std::vector<int> order;  // participants never run at the same time
    std::vector<std::unique_ptr<RateLoop>> loops;
    for (int i = 0; i < 3; ++i) {
      loops.push_back(std::make_unique<RateLoop>(clock, 10ms, 1ms));
      static constexpr std::string_view kNames[] = {"tie-a", "tie-b", "tie-c"};
      const ThreadSpec spec{kNames[i], SchedPolicy::kOther, 0, CpuSet::of({0}), 10ms, "", 64 * 1024, 1ms};
      group.add(spec, [&, i](const std::atomic<bool>& stop) {
        loops[static_cast<std::size_t>(i)]->run([&, i](LoopContext&) { order.push_back(i); }, stop);
      });
    }
    ASSERT_TRUE(group.start());
    clock.advance_to(30ms);
    group.request_stop();
    clock.shutdown();
    group.join();
    ASSERT_EQ(order, (std::vector<int>{0, 1, 2, 0, 1, 2, 0, 1, 2})) << "repeat " << repeat;
  }
}

}  // namespace
}  // namespace flyco::platform
