// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <thread>

#include "flyco/platform/clock.hpp"

namespace flyco::platform {
namespace {

using namespace std::chrono_literals;

TEST(MonotonicClock, SleepUntilReturnsAtOrAfterTheDeadline) {
  MonotonicClock clock;
  const Nanos t0 = clock.now();
  for (int i = 1; i <= 5; ++i) {
    const Nanos deadline = t0 + 2ms * i;
    ASSERT_TRUE(clock.sleep_until(deadline));
    EXPECT_GE(clock.now(), deadline);
  }
  EXPECT_FALSE(clock.is_simulated());
}

TEST(MonotonicClock, DeadlineInThePastReturnsAtOnce) {
  MonotonicClock clock;
  const Nanos t0 = clock.now();
  EXPECT_TRUE(clock.sleep_until(t0 - 1s));
  EXPECT_LT(clock.now() - t0, 100ms);
}

TEST(MonotonicClock, ShutdownEndsSleeps) {
  MonotonicClock clock;
  std::thread t([&] { EXPECT_FALSE(clock.sleep_until(clock.now() + 50ms)); });
  clock.shutdown();
  t.join();
  EXPECT_FALSE(clock.sleep_until(clock.now()));
  EXPECT_FALSE(clock.charge_compute(1ms));
}

}  // namespace
}  // namespace flyco::platform
