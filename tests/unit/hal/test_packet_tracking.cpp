// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "flyco/hal/livox/packet_tracking.hpp"

namespace flyco::hal::livox {
namespace {

using Event = UdpCounterTracker::Event;
using namespace std::chrono_literals;
using platform::Nanos;

TEST(UdpCounterTracker, InOrderGapLateAndDuplicate) {
  UdpCounterTracker t;
  EXPECT_EQ(t.observe(10, 0), Event::kFirst);
  EXPECT_EQ(t.observe(11, 0), Event::kInOrder);
  EXPECT_EQ(t.observe(15, 0), Event::kGap);  // 12, 13, 14 missing
  EXPECT_EQ(t.lost(), 3U);
  EXPECT_EQ(t.observe(13, 0), Event::kLate);  // 13 was only late
  EXPECT_EQ(t.lost(), 2U);
  EXPECT_EQ(t.reordered(), 1U);
  EXPECT_EQ(t.observe(13, 0), Event::kDuplicate);
  EXPECT_EQ(t.observe(15, 0), Event::kDuplicate);
  EXPECT_EQ(t.duplicated(), 2U);
  EXPECT_EQ(t.lost(), 2U);
}

TEST(UdpCounterTracker, WrapsAroundSixteenBits) {
  UdpCounterTracker t;
  t.observe(65534, 0);
  EXPECT_EQ(t.observe(65535, 0), Event::kInOrder);
  EXPECT_EQ(t.observe(0, 0), Event::kInOrder);
  EXPECT_EQ(t.observe(2, 0), Event::kGap);
  EXPECT_EQ(t.lost(), 1U);
}

TEST(UdpCounterTracker, NewFrameRestartIsNotLoss) {
  UdpCounterTracker t;
  t.observe(500, 3);
  EXPECT_EQ(t.observe(0, 4), Event::kRestart);
  EXPECT_EQ(t.observe(1, 4), Event::kInOrder);
  EXPECT_EQ(t.lost(), 0U);
  EXPECT_EQ(t.restarts(), 1U);
}

TEST(UdpCounterTracker, FarBehindResynchronises) {
  UdpCounterTracker t;
  t.observe(1000, 0);
  EXPECT_EQ(t.observe(100, 0), Event::kRestart);
  EXPECT_EQ(t.observe(101, 0), Event::kInOrder);
  EXPECT_EQ(t.lost(), 0U);
}

TEST(SensorTimeMapper, UsesTheSmallestDelayAndFollowsDrift) {
  SensorTimeMapper m(1s);
  m.observe(1'000'000, Nanos{5'000'000});  // delay floor unknown yet: offset 4 ms
  m.observe(2'000'000, Nanos{5'500'000});  // 3.5 ms: smaller delay wins
  EXPECT_EQ(m.to_stack(2'000'000), Nanos{5'500'000});
  m.observe(3'000'000, Nanos{7'000'000});  // 4 ms: larger, ignored
  EXPECT_EQ(m.to_stack(3'000'000), Nanos{6'500'000});
  // The delay floor rises to 5 ms: the old floor is kept for one more window, then forgotten.
  m.observe(1'000'000'000, Nanos{1'005'000'000});
  EXPECT_EQ(m.to_stack(1'000'000'000), Nanos{1'003'500'000});
  m.observe(2'100'000'000, Nanos{2'105'000'000});
  EXPECT_EQ(m.to_stack(2'100'000'000), Nanos{2'105'000'000});
}

}  // namespace
}  // namespace flyco::hal::livox
