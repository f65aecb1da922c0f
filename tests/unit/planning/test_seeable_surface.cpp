// SPDX-License-Identifier: Apache-2.0
// seeable_from_above: the closed form against a search over the incidence cone and the range,
// and the cases it exists for (a floor's underside a hand's width up, a soffit, a wall's foot).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1, 1), height(-1, 4);
  int disagreements = 0, unseeable = 0, tried = 0;
  for (; tried < 400; ++tried) {
    Eigen::Vector3f n(unit(rng), unit(rng), unit(rng) - 0.6F);  // leaning down, where the answer varies
    if (n.norm() < 0.1F) continue;
    n.normalize();
    const Eigen::Vector3f p(0, 0, height(rng));
    const bool closed = seeable_from_above(p, n, kReach);
    unseeable += closed ? 0 : 1;
    // The search's grid is 1 degree and 1/20 of the range: close to the boundary it may miss
    // by that much, so only clear cases count against the closed form.
    const bool search = seeable_by_search(p, n, kReach);
    if (closed != search && std::abs(highest_camera(p, n, kReach) - kReach.lowest_camera) > 0.2F) ++disagreements;
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(unseeable, 20) << "the draw must reach the unseeable side to test it";
  EXPECT_LT(unseeable, tried - 20) << "and the seeable side";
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
