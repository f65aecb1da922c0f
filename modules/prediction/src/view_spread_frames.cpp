// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/view_spread_frames.hpp"

#include <limits>
#include <opencv2/core.hpp>

namespace flyco::prediction {
namespace {

double camera_distance(const perception::SegmentedFrame& a, const perception::SegmentedFrame& b) {
  return (a.view.world_from_camera.translation() - b.view.world_from_camera.translation()).norm();
}

}  // namespace

ViewSpreadFrames::ViewSpreadFrames(ViewSpreadConfig config) : config_(config) { kept_.reserve(config_.capacity); }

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
  // The kept camera nearest this one.
  std::size_t nearest = 0;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    const double d = camera_distance(kept_[i], frame);
    if (d < nearest_distance) nearest_distance = d, nearest = i;
  }
  if (nearest_distance < config_.same_place) {
    if (frame.frame <= kept_[nearest].frame) return false;  // already kept, or older than what is
    keep_at(nearest, frame);
    return true;
  }
  if (kept_.size() < config_.capacity) {
    kept_.emplace_back();
    keep_at(kept_.size() - 1, frame);
    return true;
  }
  // Full: the closest two kept cameras; this view widens the spread if it stands farther from
  // all of them than those two stand apart.
  std::size_t older = 0;
  double closest_pair = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < kept_.size(); ++i)
    for (std::size_t j = i + 1; j < kept_.size(); ++j) {
      const double d = camera_distance(kept_[i], kept_[j]);
      if (d < closest_pair) closest_pair = d, older = kept_[i].frame < kept_[j].frame ? i : j;
    }
  if (nearest_distance <= closest_pair) return false;
  keep_at(older, frame);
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
