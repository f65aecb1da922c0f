// SPDX-License-Identifier: Apache-2.0
#include <opencv2/imgproc.hpp>

#include "flyco/perception/segmenter.hpp"

namespace flyco::perception {

cv::Rect mask_box(const cv::Mat1b& mask) {
  if (mask.empty()) return {};
  return cv::boundingRect(mask);
}

double box_iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

double pixel_iou(const cv::Mat1b& a, const cv::Mat1b& b) {
  if (a.empty() || b.empty() || a.size() != b.size()) return 0.0;
  cv::Mat1b both, either;
  cv::bitwise_and(a, b, both);
  cv::bitwise_or(a, b, either);
  const int u = cv::countNonZero(either);
  return u > 0 ? double(cv::countNonZero(both)) / double(u) : 0.0;
}

}  // namespace flyco::perception
