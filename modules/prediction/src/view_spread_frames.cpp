// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/view_spread_frames.hpp"

#include <algorithm>
#include <limits>
#include <opencv2/core.hpp>

namespace flyco::prediction {
namespace {

Eigen::Vector3d camera_of(const perception::SegmentedFrame& f) { return f.view.world_from_camera.translation(); }

}  // namespace

ViewSpreadFrames::ViewSpreadFrames(ViewSpreadConfig config) : config_(config) {
  kept_.reserve(config_.capacity);
  places_.reserve(config_.capacity);
}

void ViewSpreadFrames::keep_at(std::size_t slot, const perception::SegmentedFrame& frame) {
  perception::SegmentedFrame& k = kept_[slot];
  k.frame = frame.frame;
  k.t = frame.t;
  frame.image.copyTo(k.image);  // into the slot's own buffers once they have the frame's size
  frame.mask.copyTo(k.mask);
  k.view = frame.view;
}

bool ViewSpreadFrames::offer(const perception::SegmentedFrame& frame) {
  if (config_.capacity == 0 || frame.mask.empty() || cv::countNonZero(frame.mask) == 0) return false;
  if (!frame.view.world_from_camera.translation().allFinite()) return false;
  // The kept place nearest this camera.
  const Eigen::Vector3d camera = camera_of(frame);
  std::size_t nearest = 0;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    const double d = (places_[i] - camera).norm();
    if (d < nearest_distance) nearest_distance = d, nearest = i;
  }
  if (nearest_distance < config_.same_place) {
    if (frame.frame <= kept_[nearest].frame) return false;  // already kept, or older than what is
    keep_at(nearest, frame);  // the newer mask; the slot keeps its place
    return true;
  }
  if (kept_.size() < config_.capacity) {
    kept_.emplace_back();
    places_.push_back(camera);
    keep_at(kept_.size() - 1, frame);
    return true;
  }
  // Full: the closest two kept places; this view widens the spread if it stands farther from
  // all of them than those two stand apart. It takes the place of the one of the two that the
  // others crowd more (its nearest third place is nearer), so the ends of a path stay; the
  // older one when that is even.
  std::size_t pair_i = 0, pair_j = 0;
  double closest_pair = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < kept_.size(); ++i)
    for (std::size_t j = i + 1; j < kept_.size(); ++j) {
      const double d = (places_[i] - places_[j]).norm();
      if (d < closest_pair) closest_pair = d, pair_i = i, pair_j = j;
    }
  if (nearest_distance <= closest_pair) return false;
  const auto nearest_third = [&](std::size_t self, std::size_t partner) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < kept_.size(); ++k)
      if (k != self && k != partner) d = std::min(d, (places_[k] - places_[self]).norm());
    return d;
  };
  const double crowd_i = nearest_third(pair_i, pair_j), crowd_j = nearest_third(pair_j, pair_i);
  const std::size_t older = kept_[pair_i].frame < kept_[pair_j].frame ? pair_i : pair_j;
  const std::size_t gone = crowd_i < crowd_j ? pair_i : crowd_j < crowd_i ? pair_j : older;
  places_[gone] = camera;
  keep_at(gone, frame);
  return true;
}

void ViewSpreadFrames::merge_into(std::vector<perception::SegmentedFrame>& newest) {
  const std::size_t fresh = newest.size();
  for (std::size_t i = 0; i < fresh; ++i) offer(newest[i]);
  for (const perception::SegmentedFrame& k : kept_) {
    bool held = false;
    for (std::size_t i = 0; i < fresh && !held; ++i) held = newest[i].frame == k.frame;
    if (!held) newest.push_back(k);
  }
}

}  // namespace flyco::prediction
