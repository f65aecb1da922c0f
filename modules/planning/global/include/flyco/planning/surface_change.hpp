// SPDX-License-Identifier: Apache-2.0
#pragma once
// How far a predicted surface moved from one prediction to the next: the mission's test that
// "the prediction has stopped changing" (paper, Methodology: all modules update until the
// mission terminates) reads this figure.
//
// Each surface's samples are measured against the other surface itself, its triangles, not
// against the other's samples. So the figure does not depend on how densely or where either
// surface was sampled: an unchanged surface reads 0 however it is sampled. (A point-to-point
// chamfer distance between two samplings of the same surface reads about a third of their
// spacing; with the 2 048-point predictions that was 0.3 m, most of the 0.5 m "settled" bar.)
#include <Eigen/Core>
#include <vector>

#include "flyco/planning/triangle_bvh.hpp"

namespace flyco::planning {

struct SampledSurface {
  const std::vector<Eigen::Vector3f>* samples = nullptr;  // m, world: points on the surface
  const TriangleBvh* triangles = nullptr;                  // the surface itself
};

// The symmetric mean distance, m: half the mean distance of a's samples to b's triangles plus
// half the mean of b's samples to a's triangles. A sample farther than `cap` from the other
// surface (a wing one prediction has and the other lacks) counts as `cap`, so that one such part
// weighs by its size, not by how far away it is. NaN when either side is empty.
float surface_change(const SampledSurface& a, const SampledSurface& b, float cap);

// About n of `points`, every k-th from the first, into `out` (its capacity kept): the samples a
// surface is measured by, spread over the sampling's order.
void thin_samples(const std::vector<Eigen::Vector3f>& points, std::size_t n, std::vector<Eigen::Vector3f>& out);

}  // namespace flyco::planning
