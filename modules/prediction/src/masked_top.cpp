// SPDX-License-Identifier: Apache-2.0
#include "masked_top.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace flyco::prediction {

namespace {

// Samples of the footprint: its corners drawn a tenth towards the centre (on the outline a
// sample sits on the silhouette's edge), and a grid of about 7 x 7 inside.
std::vector<cv::Point2f> footprint_samples(const std::vector<cv::Point2f>& footprint) {
  std::vector<cv::Point2f> samples;
  if (footprint.empty()) return samples;
  cv::Point2f centre(0, 0);
  for (const auto& p : footprint) centre += p;
  centre *= 1.0F / float(footprint.size());
  samples.push_back(centre);
  for (const auto& p : footprint) samples.push_back(p + 0.1F * (centre - p));
  const cv::Rect2f box = cv::boundingRect(footprint);
  const float spacing = std::max(box.width, box.height) / 6.0F;
  if (spacing <= 0) return samples;
  for (float y = box.y + 0.5F * spacing; y < box.y + box.height; y += spacing) {
    for (float x = box.x + 0.5F * spacing; x < box.x + box.width; x += spacing) {
      if (cv::pointPolygonTest(footprint, cv::Point2f(x, y), false) >= 0) samples.emplace_back(x, y);
    }
  }
  return samples;
}

struct PreparedFrame {
  Eigen::Isometry3d camera_from_local;
  float camera_z = 0;  // normalised height of the camera
  const hal::CameraIntrinsics* k = nullptr;
  const cv::Mat1b* mask = nullptr;
  cv::Mat1f to_mask;   // px from each pixel to the nearest mask pixel
  double slack_px = 0;
};

}  // namespace

float masked_top(std::span<const MaskedFrame> frames, const std::vector<cv::Point2f>& footprint, const MaskedTopOptions& o) {
  std::vector<PreparedFrame> prepared;
  for (const MaskedFrame& f : frames) {
    if (f.camera == nullptr || f.mask == nullptr || f.mask->empty() || cv::countNonZero(*f.mask) == 0) continue;
    PreparedFrame p;
    p.camera_from_local = f.camera->local_from_camera.inverse(Eigen::Isometry);
    p.camera_z = float(f.camera->local_from_camera.translation().z());
    p.k = &f.camera->intrinsics;
    p.mask = f.mask;
    p.slack_px = std::max(0.5, o.margin_px * double(f.mask->cols) / 252.0);  // as the silhouette carving's
    cv::Mat1b outside;
    cv::compare(*f.mask, 0, outside, cv::CMP_EQ);
    cv::distanceTransform(outside, p.to_mask, cv::DIST_L2, 3);
    prepared.push_back(std::move(p));
  }
  float top = o.observed_top;
  if (prepared.empty() || !(o.step > 0)) return top;
  const std::vector<cv::Point2f> samples = footprint_samples(footprint);
  const double radius = 0.5 * double(o.step);
  for (float z = o.observed_top + o.step; z <= o.limit; z += o.step) {
    std::size_t target = 0;
    for (const auto& s : samples) {
      const Eigen::Vector3d point(s.x, s.y, z);
      bool vouched = false, refuted = false;
      for (const PreparedFrame& f : prepared) {
        const Eigen::Vector3d c = f.camera_from_local * point;
        if (c.z() <= 1e-3) continue;  // behind the camera: it says nothing
        const double u = f.k->fx * c.x() / c.z() + f.k->cx, v = f.k->fy * c.y() / c.z() + f.k->cy;
        if (!(u >= 0 && v >= 0 && u < f.mask->cols && v < f.mask->rows)) continue;
        const int x = int(u), y = int(v);
        if (f.to_mask(y, x) > radius * f.k->fx / c.z() + f.slack_px) {
          refuted = true;
          break;
        }
        vouched = vouched || ((*f.mask)(y, x) != 0 && f.camera_z <= z);
      }
      if (vouched && !refuted) ++target;
    }
    if (target >= o.min_samples) top = z + 0.5F * o.step;
  }
  return std::min(top, o.limit);
}

}  // namespace flyco::prediction
