// SPDX-License-Identifier: Apache-2.0
#include "masked_top.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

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
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();  // the camera, normalised
  const hal::CameraIntrinsics* k = nullptr;
  const cv::Mat1b* mask = nullptr;
  cv::Mat1f to_mask;   // px from each pixel to the nearest mask pixel
  double slack_px = 0;
};

// The cells (of `cell`) that hold observed points: what a line of sight cannot pass. A set of
// cells rather than PointBuckets' radius search: a march step asks about one cell, not 27.
class Occluders {
 public:
  Occluders(std::span<const Eigen::Vector3f> points, float cell) : cell_(cell) {
    cells_.reserve(points.size());
    for (const auto& p : points)
      if (p.allFinite()) cells_.insert(key(p.cast<double>()));
  }
  // Whether the segment from `eye` to `target` passes an occupied cell before the last 1.5
  // cells short of `target` (the target's own neighbourhood, the roof edge under it, does not
  // hide it).
  bool hidden(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) const {
    const Eigen::Vector3d d = target - eye;
    const double length = d.norm(), step = 0.5 * double(cell_);
    for (double t = 0; t < length - 1.5 * double(cell_); t += step)
      if (cells_.count(key(eye + d * (t / length))) != 0) return true;
    return false;
  }

 private:
  std::int64_t key(const Eigen::Vector3d& p) const {
    const auto c = [&](double v) { return std::int64_t(std::floor(v / double(cell_))) + (std::int64_t(1) << 20); };
    return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
  }
  float cell_;
  std::unordered_set<std::int64_t> cells_;
};

}  // namespace

float masked_top(std::span<const MaskedFrame> frames, const std::vector<cv::Point2f>& footprint, std::span<const Eigen::Vector3f> observed,
                 const MaskedTopOptions& o) {
  std::vector<PreparedFrame> prepared;
  for (const MaskedFrame& f : frames) {
    if (f.camera == nullptr || f.mask == nullptr || f.mask->empty() || cv::countNonZero(*f.mask) == 0) continue;
    PreparedFrame p;
    p.camera_from_local = f.camera->local_from_camera.inverse(Eigen::Isometry);
    p.eye = f.camera->local_from_camera.translation();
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
  const Occluders occluders(observed, 2 * o.step);  // two levels wide: wider than the observed points' spacing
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
        vouched = vouched || ((*f.mask)(y, x) != 0 && float(f.eye.z()) <= z && !occluders.hidden(f.eye, point));
      }
      if (vouched && !refuted) ++target;
    }
    if (target >= o.min_samples) top = z + 0.5F * o.step;
  }
  return std::min(top, o.limit);
}

}  // namespace flyco::prediction
