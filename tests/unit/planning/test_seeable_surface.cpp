// SPDX-License-Identifier: Apache-2.0
// seeable_from_above: the closed form against a search over the incidence cone and the range,
// and the cases it exists for (a floor's underside a hand's width up, a soffit, a wall's foot).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "flyco/planning/seeable_surface.hpp"

namespace flyco::planning {
namespace {

constexpr float kDeg = float(M_PI) / 180.0F;
const CameraReach kReach{.lowest_camera = 1.0F, .max_incidence = 70 * kDeg, .min_range = 0.55F, .max_range = 8.0F};

// Any camera on a fine grid of directions within the cone and of ranges at or above the floor.
bool seeable_by_search(const Eigen::Vector3f& p, const Eigen::Vector3f& n, const CameraReach& r) {
  for (int i = 0; i <= 180; ++i)
    for (int j = 0; j < 360; j += 2) {
      const float el = (-90.0F + float(i)) * kDeg, az = float(j) * kDeg;
      const Eigen::Vector3f u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      if (u.dot(n) < std::cos(r.max_incidence)) continue;
      for (int k = 0; k <= 20; ++k) {
        const float d = r.min_range + (r.max_range - r.min_range) * float(k) / 20.0F;
        if ((p + d * u).z() >= r.lowest_camera) return true;
      }
    }
  return false;
}

TEST(SeeableSurface, AgreesWithASearchOverTheConeAndTheRange) {
  // A grid, not a random draw: the answer depends on the point's height and the normal's
  // elevation only, so a grid over both reaches either side by construction and gives the same
  // cases on every build (a random draw through a float distribution does not: on aarch64 the
  // contracted multiply-adds moved it). The azimuth turns with the row to exercise the rest.
  int disagreements = 0, unseeable = 0, tried = 0;
  for (int e = -90; e <= 30; e += 4)
    for (int h = 0; h <= 10; ++h, ++tried) {
      const float el = float(e) * kDeg, az = float(37 * e + 11 * h) * kDeg;
      const Eigen::Vector3f n(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Vector3f p(0, 0, -1.0F + 0.4F * float(h));
      const bool closed = seeable_from_above(p, n, kReach);
      unseeable += closed ? 0 : 1;
      // The search's grid is 1 degree and 1/20 of the range: close to the boundary it may miss
      // by that much, so only clear cases count against the closed form.
      const bool search = seeable_by_search(p, n, kReach);
      if (closed != search && std::abs(highest_camera(p, n, kReach) - kReach.lowest_camera) > 0.2F) {
        ++disagreements;
        ADD_FAILURE() << "height " << p.z() << " m, normal elevation " << e << " deg: closed form says "
                      << closed << ", the search " << search;
      }
    }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(unseeable, 30) << "the grid must reach the unseeable side to test it";
  EXPECT_LT(unseeable, tried - 30) << "and the seeable side";
  std::printf("%d of %d cases unseeable\n", unseeable, tried);
}

TEST(SeeableSurface, LowUndersidesAreOutAndWhatACameraCanReachIsIn) {
  const Eigen::Vector3f down(0, 0, -1), wall(1, 0, 0), up(0, 0, 1);
  EXPECT_FALSE(seeable_from_above({0, 0, 0.0F}, down, kReach)) << "a bottom lying on the ground";
  EXPECT_FALSE(seeable_from_above({0, 0, 0.6F}, down, kReach)) << "a floor's underside 0.6 m up";
  EXPECT_TRUE(seeable_from_above({0, 0, 3.0F}, down, kReach)) << "a soffit at 3 m, from below";
  EXPECT_TRUE(seeable_from_above({0, 0, 0.05F}, wall, kReach)) << "a wall's foot, from the side";
  EXPECT_TRUE(seeable_from_above({0, 0, 0.0F}, up, kReach));
  // Leaning 60 degrees off straight down at 0.2 m: the cone's highest ray is 40 degrees above
  // the horizon, so a camera a few metres off sees it.
  const Eigen::Vector3f slope(std::sin(60 * kDeg), 0, -std::cos(60 * kDeg));
  EXPECT_TRUE(seeable_from_above({0, 0, 0.2F}, slope, kReach));
  // A floor higher than the point and a range too short to climb to it.
  CameraReach short_reach = kReach;
  short_reach.lowest_camera = 2.5F;
  short_reach.max_range = 1.0F;
  EXPECT_FALSE(seeable_from_above({0, 0, 0.2F}, slope, short_reach));
}

}  // namespace
}  // namespace flyco::planning
