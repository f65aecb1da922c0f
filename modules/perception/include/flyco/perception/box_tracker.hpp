// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mask's bounding box under a linear constant-velocity Kalman filter (paper, Eqs. 1-3):
// state [b_x, b_y, b_w, b_h] (centre and size, px) and their rates, measured by the box of
// each frame's mask. s_kf is the IoU of the predicted box with the new mask's box. Built on
// OpenCV's cv::KalmanFilter.
#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

namespace flyco::perception {

struct BoxTrackerConfig {
  float process_noise = 4.0F;       // px^2 per frame^2, on the rates
  float measurement_noise = 16.0F;  // px^2
};

class BoxTracker {
 public:
  explicit BoxTracker(BoxTrackerConfig config = {});

  // Starts over at `box` with zero rates (first frame, and every re-initialisation).
  void reset(const cv::Rect2d& box);
  bool initialised() const { return initialised_; }
  // The prediction for the next frame (call once per frame, before update()).
  cv::Rect2d predict();
  // Corrects with the frame's mask box; an empty box (no mask) skips the correction.
  void update(const cv::Rect2d& box);

 private:
  BoxTrackerConfig config_;
  cv::KalmanFilter filter_;
  bool initialised_ = false;
};

}  // namespace flyco::perception
