// SPDX-License-Identifier: Apache-2.0
// The clearance grid the mapping stage hands the local planner: filled from a map with a post,
// its trilinear distance stays within the interpolation bound of the distance field it came
// from, its gradient is the interpolant's own (finite differences agree), observed and unseen
// space keep apart, and outside its box nothing is free.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "flyco/mapping/clearance_export.hpp"

namespace flyco::mapping {
namespace {

struct PostScene {
  OccupancyMap map{[] {
    OccupancyMapConfig c;
    c.size_voxels = {128, 128, 64};  // 12.8 x 12.8 x 6.4 m
    return c;
  }()};
  DistanceField field{map, {.max_distance = 1.5F}};
  topics::ClearanceGrid grid{{.resolution = 0.2F, .size_cells = {40, 40, 20}}};  // 8 x 8 x 4 m

  PostScene() {
    map.recenter({0, 0, 2});
    // A square post 0.4 m wide at (1, 0), seen by a ring of rays from the origin's height.
    std::vector<LabeledPoint> points;
    for (float z = 0.5F; z <= 3.5F; z += 0.05F)
      for (float a = 0; a < 0.4F; a += 0.05F) {
        points.push_back({{0.8F, -0.2F + a, z}, PointLabel::kNonTarget});
        points.push_back({{0.8F + a, -0.2F, z}, PointLabel::kNonTarget});
        points.push_back({{0.8F + a, 0.2F, z}, PointLabel::kNonTarget});
      }
    map.integrate(points, {-1.0F, 0.0F, 2.0F});
    field.update();
    export_clearance(map, field, {0, 0, 2}, grid);
  }
};

TEST(ClearanceExport, InterpolatesTheDistanceFieldWithinItsBound) {
  PostScene s;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ux(-3.0F, 3.0F), uz(0.5F, 3.5F);
  float worst = 0, sum = 0;
  int n = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3f p(ux(rng), ux(rng), uz(rng));
    const float e = std::abs(s.grid.clearance(p) - s.field.distance(p));
    worst = std::max(worst, e);
    sum += e;
    ++n;
  }
  std::printf("clearance grid against the distance field: mean error %.3f m, worst %.3f m\n", sum / float(n), worst);
  // A 1-Lipschitz field sampled at 0.2 m cell centres: at most the half-diagonal, plus the
  // field's own 0.1 m voxel steps between the sample and the query point.
  EXPECT_LT(worst, 0.2F * std::sqrt(3.0F) / 2 + 0.1F);
  EXPECT_LT(sum / float(n), 0.05F);
}

TEST(ClearanceExport, GradientIsTheInterpolantsDerivative) {
  PostScene s;
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-2.0F, 2.0F), uz(1.0F, 3.0F);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3f p(u(rng), u(rng), uz(rng));
    Eigen::Vector3f g;
    s.grid.clearance_and_gradient(p, g);
    const float h = 1e-3F;
    Eigen::Vector3f fd;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3f d = Eigen::Vector3f::Zero();
      d[a] = h;
      fd[a] = (s.grid.clearance(p + d) - s.grid.clearance(p - d)) / (2 * h);
    }
    // Cell boundaries (kinks of the interpolant) within h of p would spoil the difference.
    const Eigen::Vector3f cell = (p - s.grid.origin()) / s.grid.resolution() - Eigen::Vector3f::Constant(0.5F);
    const Eigen::Vector3f frac = cell - cell.array().floor().matrix();
    if ((frac.array() < 0.01F).any() || (frac.array() > 0.99F).any()) continue;
    EXPECT_LT((fd - g).norm(), 2e-2F) << "at " << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 1500);
}

TEST(ClearanceExport, KnownWhereObservedAndNothingFreeOutsideTheBox) {
  PostScene s;
  EXPECT_TRUE(s.grid.known({-0.5F, 0.0F, 2.0F})) << "on the rays' way to the post";
  EXPECT_FALSE(s.grid.known({-3.5F, 3.5F, 0.3F})) << "no ray went there";
  EXPECT_NEAR(s.grid.clearance({1.0F, 0.0F, 2.0F}), 0.0F, 0.15F) << "inside the post's shell";
  EXPECT_EQ(s.grid.clearance({10.0F, 0.0F, 2.0F}), 0.0F);
  EXPECT_FALSE(s.grid.known({10.0F, 0.0F, 2.0F}));
  EXPECT_EQ(s.grid.clearance({0.0F, 0.0F, std::nanf("")}), 0.0F);
}

}  // namespace
}  // namespace flyco::mapping
