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
  // Counted in place: the refiner calls this every frame, and temporaries would allocate.
  std::size_t both = 0, either = 0;
  for (int v = 0; v < a.rows; ++v) {
    const std::uint8_t* pa = a[v];
    const std::uint8_t* pb = b[v];
    for (int u = 0; u < a.cols; ++u) {
      both += (pa[u] != 0) & (pb[u] != 0);
      either += (pa[u] != 0) | (pb[u] != 0);
    }
  }
  return either > 0 ? double(both) / double(either) : 0.0;
}

}  // namespace flyco::perception
