// SPDX-License-Identifier: Apache-2.0
#include "flyco/perception/box_tracker.hpp"

namespace flyco::perception {

BoxTracker::BoxTracker(BoxTrackerConfig config) : config_(config), filter_(8, 4, 0, CV_32F) {
  // F: constant velocity, one frame per step.
  filter_.transitionMatrix = cv::Mat::eye(8, 8, CV_32F);
  for (int i = 0; i < 4; ++i) filter_.transitionMatrix.at<float>(i, i + 4) = 1.0F;
  filter_.measurementMatrix = cv::Mat::zeros(4, 8, CV_32F);  // H: the box itself
  for (int i = 0; i < 4; ++i) filter_.measurementMatrix.at<float>(i, i) = 1.0F;
  filter_.processNoiseCov = cv::Mat::eye(8, 8, CV_32F) * config_.process_noise;
  filter_.measurementNoiseCov = cv::Mat::eye(4, 4, CV_32F) * config_.measurement_noise;
}

void BoxTracker::reset(const cv::Rect2d& box) {
  filter_.statePost = cv::Mat::zeros(8, 1, CV_32F);
  filter_.statePost.at<float>(0) = float(box.x + box.width / 2);
  filter_.statePost.at<float>(1) = float(box.y + box.height / 2);
  filter_.statePost.at<float>(2) = float(box.width);
  filter_.statePost.at<float>(3) = float(box.height);
  filter_.errorCovPost = cv::Mat::eye(8, 8, CV_32F) * config_.measurement_noise;
  initialised_ = !box.empty();
}

cv::Rect2d BoxTracker::predict() {
  if (!initialised_) return {};
  const cv::Mat& s = filter_.predict();
  const double w = std::max(0.0F, s.at<float>(2)), h = std::max(0.0F, s.at<float>(3));
  return {s.at<float>(0) - w / 2, s.at<float>(1) - h / 2, w, h};
}

void BoxTracker::update(const cv::Rect2d& box) {
  if (box.empty()) {
    // predict() moved statePre on; keep it as the estimate when nothing was measured.
    filter_.statePre.copyTo(filter_.statePost);
    filter_.errorCovPre.copyTo(filter_.errorCovPost);
    return;
  }
  if (!initialised_) {
    reset(box);
    return;
  }
  const cv::Mat z = (cv::Mat_<float>(4, 1) << float(box.x + box.width / 2), float(box.y + box.height / 2),
                     float(box.width), float(box.height));
  filter_.correct(z);
}

}  // namespace flyco::perception
