// SPDX-License-Identifier: Apache-2.0
// The masks' rise of the prior stands only once successive requests all show it: one request's
// rise (a mask bled past a roof's edge) is held back, a rise every request shows (a tank the
// inverted LiDAR never saw) comes after `requests` of them, as high as the lowest of them.
#include <gtest/gtest.h>

#include "flyco/prediction/rise_persistence.hpp"

namespace flyco::prediction {
namespace {

constexpr double kRoof = 11.4;  // m: the observed top

TEST(RisePersistence, OneAdmitsEachRequestsOwnRise) {
  RisePersistence p(1);
  EXPECT_DOUBLE_EQ(p.admit(7, kRoof, 30.0), 30.0);
  EXPECT_DOUBLE_EQ(p.admit(8, kRoof, kRoof), kRoof);
}

TEST(RisePersistence, ARiseInOneRequestAloneIsHeldBack) {
  RisePersistence p(3);
  EXPECT_DOUBLE_EQ(p.admit(1, kRoof, kRoof), kRoof);
  EXPECT_DOUBLE_EQ(p.admit(2, kRoof, kRoof), kRoof);
  EXPECT_DOUBLE_EQ(p.admit(3, kRoof, 30.0), kRoof) << "the requests before showed no rise";
  EXPECT_DOUBLE_EQ(p.admit(4, kRoof, kRoof), kRoof);
  EXPECT_DOUBLE_EQ(p.admit(5, kRoof, 28.0), kRoof);
  EXPECT_DOUBLE_EQ(p.admit(6, kRoof, 29.0), kRoof) << "two of three is not enough";
}

TEST(RisePersistence, ARiseEveryRequestShowsStandsAtTheLowestOfThem) {
  RisePersistence p(3);
  EXPECT_DOUBLE_EQ(p.admit(10, 8.0, 22.0), 8.0) << "the first request has nothing behind it";
  EXPECT_DOUBLE_EQ(p.admit(11, 8.0, 21.0), 8.0);
  EXPECT_DOUBLE_EQ(p.admit(12, 8.0, 23.0), 21.0);
  EXPECT_DOUBLE_EQ(p.admit(13, 8.0, 24.0), 21.0);
  EXPECT_DOUBLE_EQ(p.admit(14, 8.0, 24.5), 23.0);
}

TEST(RisePersistence, NeverBelowTheObservedTop) {
  // The LiDAR reached higher since the earlier requests' masks were judged.
  RisePersistence p(2);
  p.admit(1, 5.0, 9.0);
  EXPECT_DOUBLE_EQ(p.admit(2, 12.0, 20.0), 12.0);
}

TEST(RisePersistence, AGapInTheRequestIdsStartsOver) {
  // The onboard fallback sees only the requests made while the link was down: what it answered
  // minutes ago says nothing about the masks now.
  RisePersistence p(2);
  p.admit(1, kRoof, 30.0);
  p.admit(2, kRoof, 30.0);
  EXPECT_DOUBLE_EQ(p.admit(40, kRoof, 30.0), kRoof);
  EXPECT_DOUBLE_EQ(p.admit(41, kRoof, 30.0), 30.0);
}

TEST(RisePersistence, TheSameRequestJudgedAgainDoesNotPushOutTheOnesBefore) {
  RisePersistence p(3);
  p.admit(1, kRoof, 30.0);
  p.admit(2, kRoof, 30.0);
  EXPECT_DOUBLE_EQ(p.admit(3, kRoof, 30.0), 30.0);
  EXPECT_DOUBLE_EQ(p.admit(3, kRoof, 29.0), 29.0) << "requests 1 and 2 still count";
  EXPECT_DOUBLE_EQ(p.admit(4, kRoof, 30.0), 29.0);
}

}  // namespace
}  // namespace flyco::prediction
