// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <thread>

#include "flyco/platform/realtime.hpp"

namespace flyco::platform {
namespace {

using namespace std::chrono_literals;

ThreadSpec spec(std::string_view name, SchedPolicy policy, int priority, CpuSet cpus) {
  return ThreadSpec{name, policy, priority, cpus, 10ms, "", 64 * 1024, 1ms};
}

TEST(Realtime, CpuSetHelpers) {
  EXPECT_EQ(describe(CpuSet::of({0, 1, 2, 5, 7})), "0-2,5,7");
  EXPECT_EQ(describe(CpuSet{}), "");
  EXPECT_EQ(CpuSet::of({3, 6}).highest(), 6);
  EXPECT_EQ(fold_cpus(CpuSet::of({5}), 2), CpuSet::of({1}));
  EXPECT_EQ(fold_cpus(CpuSet::of({2, 3, 4}), 2), CpuSet::of({0, 1}));
  EXPECT_EQ(fold_cpus(CpuSet::of({7}), 8), CpuSet::of({7}));
  EXPECT_FALSE(online_cpus().empty());
}

TEST(Realtime, FifoPriorityAndAffinityAreAppliedAndReadBack) {
  if (!fifo_permitted()) GTEST_SKIP() << "SCHED_FIFO not permitted here (needs root or CAP_SYS_NICE)";
  const CpuSet cpu0 = CpuSet::of({0});
  Status result = Status::ok();
  AppliedScheduling got;
  char name[16] = {};
  std::thread([&] {
    result = apply_scheduling(spec("rt-probe", SchedPolicy::kFifo, 42, cpu0), cpu0);
    got = read_scheduling();
    pthread_getname_np(pthread_self(), name, sizeof name);
  }).join();
  ASSERT_TRUE(result) << result.message();
  EXPECT_EQ(got.os_policy, SCHED_FIFO);
  EXPECT_EQ(got.policy, SchedPolicy::kFifo);
  EXPECT_EQ(got.priority, 42);
  EXPECT_EQ(got.cpus, cpu0);
  EXPECT_STREQ(name, "rt-probe");
}

TEST(Realtime, AffinityToAnAbsentCpuFailsNamingTheThread) {
  const CpuSet absent = CpuSet::of({63});
  Status result = Status::ok();
  std::thread([&] { result = apply_scheduling(spec("no-such-cpu", SchedPolicy::kOther, 0, absent), absent); })
      .join();
  ASSERT_FALSE(result);
  EXPECT_NE(result.message().find("no-such-cpu"), std::string::npos) << result.message();
  EXPECT_NE(result.message().find("affinity"), std::string::npos) << result.message();
  EXPECT_NE(result.message().find("{63}"), std::string::npos) << result.message();
}

TEST(Realtime, FifoPriorityOutOfRangeIsRefused) {
  const CpuSet cpu0 = CpuSet::of({0});
  Status result = Status::ok();
  std::thread([&] { result = apply_scheduling(spec("bad-prio", SchedPolicy::kFifo, 100, cpu0), cpu0); })
      .join();
  ASSERT_FALSE(result);
  EXPECT_NE(result.message().find("bad-prio"), std::string::npos) << result.message();
}

TEST(Realtime, MemoryLockingWorksOrSaysWhy) {
  const Status s = lock_memory();
  if (!s) {
    EXPECT_NE(s.message().find("mlockall"), std::string::npos);
    GTEST_SKIP() << s.message();
  }
  unlock_memory();
}

}  // namespace
}  // namespace flyco::platform
