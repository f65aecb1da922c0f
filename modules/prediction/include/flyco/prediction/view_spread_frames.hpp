// SPDX-License-Identifier: Apache-2.0
#pragma once
// The segmented frames a prediction request carries, from views spread round the target rather
// than only the newest. The shared frame buffer holds the last eight frames, under a second of
// flight from about one pose: their masks carved one visual hull and raised the prior to what
// one view showed (GeometricPredictor's masked top), so the predicted top came and went from one
// request to the next as the drone turned (fire station, seed 1: one global cycle in nine
// planned on a prediction 20 % larger than those round it, against one in twenty without the
// rise). This memory keeps up to `capacity` frames whose cameras stand apart: a frame with the
// target in its mask is kept when its camera stands farther from every kept camera than the
// closest two kept ones stand from each other, taking the older one's place; one from within
// `same_place` of a kept camera replaces that frame (the newer mask of the same view).
// Known defect, kept on purpose for now: distances are measured from the replacing frame, so
// at flight speed each new frame is within `same_place` of the last kept one and the single
// slot creeps along with the drone; in flight the memory holds one frame, among the newest.
// The fix (branch wip/view-spread) made the fire station's predictions open rooms behind the
// bay doors to the planner, so it waits for that (issue 8's note of 2026-12-18).
// The prediction thread owns it; once its slots are filled, offering copies into their
// buffers and allocates nothing.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "flyco/perception/segmented_frame_buffer.hpp"

namespace flyco::prediction {

struct ViewSpreadConfig {
  std::size_t capacity = 8;
  double same_place = 1.0;  // m between camera centres
};

class ViewSpreadFrames {
 public:
  explicit ViewSpreadFrames(ViewSpreadConfig config = {});

  // Returns whether the frame was kept. Frames with nothing in their mask are not.
  bool offer(const perception::SegmentedFrame& frame);
  const std::vector<perception::SegmentedFrame>& frames() const { return kept_; }
  // A request's frames: offers each of `newest` (the shared buffer's snapshot), then appends
  // the kept frames it does not hold. The appended ones share the kept frames' pixels (OpenCV
  // headers), valid until the next offer; readers must not write to them.
  void merge_into(std::vector<perception::SegmentedFrame>& newest);

 private:
  void keep_at(std::size_t slot, const perception::SegmentedFrame& frame);

  ViewSpreadConfig config_;
  std::vector<perception::SegmentedFrame> kept_;
};

}  // namespace flyco::prediction
