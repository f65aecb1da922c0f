// SPDX-License-Identifier: Apache-2.0
#pragma once
// Coverage targets' normals averaged over the surface around them. The predicted mesh is the
// boundary of a voxel solid (prediction/solid_mesher.hpp): on a wall that runs across the grid
// its facets are a staircase, each facet's normal tens of degrees off the wall's. On the house
// row the planner mesh's normals were off the true surface's by a median 24 degrees, and 44 %
// of its area by more than 30 (bench_prediction --replay --truth, issue 8, session 41); the
// planner judges each target's visibility at 70 degrees incidence by that normal, so a
// staircase facet asks for a viewpoint the real wall does not need.
#include "flyco/planning/viewpoint_generation.hpp"

namespace flyco::planning {

// Each target's normal becomes the area-weighted mean of the normals of the targets within
// `radius` of it (itself included) that face its side (the opposite faces of a thin leg do not
// cancel), renormalised. radius <= 0: unchanged.
void smooth_target_normals(CoverageTargets& targets, float radius);

}  // namespace flyco::planning
