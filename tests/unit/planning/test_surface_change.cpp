// SPDX-License-Identifier: Apache-2.0
// The prediction-movement measure the completion rule reads: an unchanged surface reads zero
// whatever its sampling, a moved one reads how far it moved, and a part only one surface has
// counts by its share of the surface, capped.
#include <gtest/gtest.h>

#include <cmath>

#include "flyco/planning/global_planner.hpp"
#include "flyco/planning/surface_change.hpp"
#include "voxel_solids.hpp"

namespace flyco::planning {
namespace {

struct Built {
  SurfaceMesh mesh;
  TriangleBvh bvh;
  std::vector<Eigen::Vector3f> samples;
  SampledSurface view() const { return {&samples, &bvh}; }
};

Built built(SurfaceMesh mesh, float spacing) {
  Built b;
  b.mesh = std::move(mesh);
  b.bvh.build(b.mesh);
  b.samples = sample_surface(b.mesh, spacing).points;
  return b;
}

SurfaceMesh shifted(SurfaceMesh m, const Eigen::Vector3f& by) {
  for (auto& v : m.vertices) v += by;
  return m;
}

TEST(SurfaceChange, TheSameSurfaceSampledTwoWaysReadsZero) {
  const Built fine = built(test::box_block(4, 4, 4), 0.3F);
  const Built coarse = built(test::box_block(4, 4, 4), 0.45F);
  EXPECT_LT(surface_change(fine.view(), coarse.view(), 5.0F), 1e-4F);
  // What the sample-to-sample chamfer distance it replaces reads for the same pair.
  EXPECT_GT(chamfer_distance(fine.samples, coarse.samples), 0.05F);
}

TEST(SurfaceChange, AMovedSurfaceReadsHowFarItMovedAndEitherOrderReadsTheSame) {
  const Built box = built(test::box_block(4, 4, 4), 0.3F);
  const Built moved = built(shifted(test::box_block(4, 4, 4), {0.3F, 0, 0}), 0.3F);
  const float change = surface_change(box.view(), moved.view(), 5.0F);
  // The two faces across the move are 0.3 m off; the four along it lie in the same planes except
  // for the 0.3 m strip one box has beyond the other: (2 x 0.3 + 4 x 0.3 x 0.15 / 4) / 6 m.
  EXPECT_NEAR(change, (2 * 0.3F + 4 * 0.3F * 0.15F / 4) / 6, 0.01F);
  EXPECT_FLOAT_EQ(change, surface_change(moved.view(), box.view(), 5.0F));
}

TEST(SurfaceChange, APartOnlyOneSurfaceHasCountsByItsShareCapped) {
  // One 4 m cube, then that cube and a second one 8 m away: half of the second surface is
  // `cap` from the first, the rest of both lies on the other.
  const Built one = built(test::voxel_solid(4, 4, 4, 1.0F, {0, 0, 0}, [](int, int, int) { return true; }), 0.3F);
  const Built two = built(test::voxel_solid(16, 4, 4, 1.0F, {0, 0, 0}, [](int i, int, int) { return i < 4 || i >= 12; }), 0.3F);
  const float cap = 2.0F;
  EXPECT_NEAR(surface_change(one.view(), two.view(), cap), 0.5F * (0.0F + 0.5F * cap), 0.02F);
}

TEST(SurfaceChange, NothingToCompareIsNotANumber) {
  const Built box = built(test::box_block(4, 4, 4), 0.5F);
  const std::vector<Eigen::Vector3f> none;
  const TriangleBvh empty;
  EXPECT_TRUE(std::isnan(surface_change(box.view(), {&none, &box.bvh}, 5.0F)));
  EXPECT_TRUE(std::isnan(surface_change(box.view(), {&box.samples, &empty}, 5.0F)));
  EXPECT_TRUE(std::isnan(surface_change(box.view(), {}, 5.0F)));
  EXPECT_TRUE(std::isnan(surface_change(box.view(), box.view(), 0.0F)));
}

TEST(SurfaceChange, ThinnedSamplesAreEveryKthFromTheFirst) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 10; ++i) points.emplace_back(float(i), 0, 0);
  std::vector<Eigen::Vector3f> out{Eigen::Vector3f::Constant(99)};  // what was there goes
  thin_samples(points, 3, out);
  ASSERT_EQ(out.size(), 4U);
  for (std::size_t k = 0; k < out.size(); ++k) EXPECT_EQ(out[k].x(), float(3 * k));
  thin_samples(points, 50, out);
  EXPECT_EQ(out.size(), points.size()) << "asking for more than there are gives them all";
}

}  // namespace
}  // namespace flyco::planning
