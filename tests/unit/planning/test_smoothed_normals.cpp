// SPDX-License-Identifier: Apache-2.0
// smooth_target_normals: a staircase's facets take the wall's normal; a thin slab's two faces
// do not cancel; radius 0 changes nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "flyco/planning/smoothed_normals.hpp"

namespace flyco::planning {
namespace {

// A wall at 45 degrees across the grid, built as voxel faces: steps of `step` m, each a face
// facing +x and one facing +y, sampled every `spacing` m along z.
CoverageTargets staircase(float step, int steps, float spacing) {
  CoverageTargets t;
  for (int i = 0; i < steps; ++i)
    for (float z = 0; z < 3.0F; z += spacing) {
      const float x = float(i) * step, y = -float(i) * step;
      t.points.emplace_back(x, y - 0.5F * step, z);  // the face facing +x
      t.normals.emplace_back(1, 0, 0);
      t.areas.push_back(step * spacing);
      t.points.emplace_back(x + 0.5F * step, y, z);  // the step's face facing +y
      t.normals.emplace_back(0, 1, 0);
      t.areas.push_back(step * spacing);
    }
  return t;
}

float degrees_between(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0F, 1.0F)) * 180.0F / float(M_PI);
}

TEST(SmoothedNormals, AStaircaseTakesItsWallsNormal) {
  CoverageTargets t = staircase(0.25F, 24, 0.25F);
  const Eigen::Vector3f wall(1, 1, 0);
  ASSERT_NEAR(degrees_between(t.normals[0], wall), 45.0F, 1e-3F);
  smooth_target_normals(t, 1.0F);
  // Away from the ends (where only one side's steps are within reach).
  float worst = 0;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const float along = (t.points[i].x() - t.points[i].y()) / std::sqrt(2.0F);
    if (along > 1.5F && along < 0.25F * 24 * std::sqrt(2.0F) - 1.5F) worst = std::max(worst, degrees_between(t.normals[i], wall));
  }
  EXPECT_LT(worst, 3.0F);
}

TEST(SmoothedNormals, AThinSlabsFacesStayOppositeAndRadiusZeroChangesNothing) {
  CoverageTargets t;
  for (float y = 0; y < 2.0F; y += 0.2F)
    for (float z = 0; z < 2.0F; z += 0.2F) {
      t.points.emplace_back(0.1F, y, z);
      t.normals.emplace_back(1, 0, 0);
      t.areas.push_back(0.04F);
      t.points.emplace_back(-0.1F, y, z);
      t.normals.emplace_back(-1, 0, 0);
      t.areas.push_back(0.04F);
    }
  CoverageTargets same = t;
  smooth_target_normals(same, 0.0F);
  for (std::size_t i = 0; i < t.normals.size(); ++i) EXPECT_EQ(same.normals[i], t.normals[i]);
  smooth_target_normals(t, 1.0F);
  for (std::size_t i = 0; i < t.normals.size(); ++i) {
    const float side = t.points[i].x() > 0 ? 1.0F : -1.0F;
    EXPECT_NEAR(t.normals[i].x(), side, 1e-5F) << "target " << i;
  }
}

}  // namespace
}  // namespace flyco::planning
