// SPDX-License-Identifier: Apache-2.0
#pragma once
// How high the target stands above the highest point the LiDAR saw, by the frames' masks.
//
// A Mid-360 hung under the body is blind above +7 degrees: flying round the legs of a water
// tower it never sees the tank, yet the camera does. The predictor's prior volume stops at the
// observed top, so without this the planner never goes up to the tank. Over the footprint, a
// sample above the observed top counts as target when some frame shows it inside its mask from
// level or below (the line of sight beyond it rises away from everything observed, so the mask
// there is the target's own) and no frame that sees it shows it away from the mask (the visual
// hull). A frame looking down cannot vouch for a sample: behind it lies the observed roof. Nor
// can a frame whose line of sight to the sample passes through observed surface first: there
// the mask is that surface's. A camera low and close to a wall the LiDAR saw to its top sees
// the wall over all of the space above the roof behind it (the fire station, seed 1: eight
// frames from under the south wall raised the prior from 11.4 m to as much as 21 m for single
// predictions, and each such prediction sent the route after a roof that is not there).
// Space the LiDAR has seen empty is carved afterwards as elsewhere. That guard still let single
// requests through (fire station, seed 3: 15 of its 26 estimate flips), so the predictor takes
// a rise only once successive requests show it (rise_persistence.hpp).
#include <span>
#include <vector>

#include <opencv2/core/types.hpp>

#include "flyco/prediction/prediction_request.hpp"

namespace flyco::prediction {

struct MaskedFrame {
  const RequestCamera* camera = nullptr;
  const cv::Mat1b* mask = nullptr;  // 255 = target
};

struct MaskedTopOptions {
  float observed_top = 0;    // normalised height of the highest observed point
  float limit = 0;           // highest height to look at
  float step = 0;            // between the levels looked at (normalised)
  double margin_px = 1;      // mask slack for segmentation error, px of a 252 px wide mask
  std::size_t min_samples = 2;  // a level counts with this many target samples (one is noise)
};

// The highest level (normalised z, at most options.limit) with target samples over the
// footprint polygon (x, y of the observed points' convex hull); options.observed_top when none.
// `observed` are the observed points (normalised), the occluders of the lines of sight.
float masked_top(std::span<const MaskedFrame> frames, const std::vector<cv::Point2f>& footprint, std::span<const Eigen::Vector3f> observed,
                 const MaskedTopOptions& options);

}  // namespace flyco::prediction
