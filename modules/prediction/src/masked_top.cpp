// SPDX-License-Identifier: Apache-2.0
#include "masked_top.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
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

// Where the segment from `from` to `to` (x, y) enters the convex `polygon`, as a fraction of its
// length (Cyrus-Beck): 0 when `from` is inside, 1 when the polygon is degenerate.
float entry_fraction(const cv::Point2f& from, const cv::Point2f& to, const std::vector<cv::Point2f>& polygon) {
  if (polygon.size() < 3) return 1;
  double area2 = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const cv::Point2f& a = polygon[i];
    const cv::Point2f& b = polygon[(i + 1) % polygon.size()];
    area2 += double(a.x) * b.y - double(b.x) * a.y;
  }
  const double d_x = double(to.x) - from.x, d_y = double(to.y) - from.y;
  double enter = 0, leave = 1;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const cv::Point2f& a = polygon[i];
    const cv::Point2f& b = polygon[(i + 1) % polygon.size()];
    // The edge's outward normal, whichever way the hull winds.
    const double n_x = area2 > 0 ? double(b.y) - a.y : double(a.y) - b.y;
    const double n_y = area2 > 0 ? double(a.x) - b.x : double(b.x) - a.x;
    const double num = n_x * (double(from.x) - a.x) + n_y * (double(from.y) - a.y), den = n_x * d_x + n_y * d_y;
    if (den == 0) {
      if (num > 0) return 1;  // parallel and outside: take the sample itself
      continue;
    }
    const double t = -num / den;
    if (den < 0) enter = std::max(enter, t);
    else leave = std::min(leave, t);
  }
  return enter <= leave ? float(std::clamp(enter, 0.0, 1.0)) : 1.0F;
}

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
  // Per frame and sample, where the line of sight enters the footprint's column (x, y only, so
  // the same at every level).
  std::vector<float> entry(prepared.size() * samples.size());
  for (std::size_t f = 0; f < prepared.size(); ++f)
    for (std::size_t i = 0; i < samples.size(); ++i)
      entry[f * samples.size() + i] =
          entry_fraction(cv::Point2f(float(prepared[f].eye.x()), float(prepared[f].eye.y())), samples[i], footprint);
  // Per sample, the highest level its masks vouch for.
  std::vector<float> evidence(samples.size(), -std::numeric_limits<float>::infinity());
  for (float z = o.observed_top + o.step; z <= o.limit; z += o.step) {
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Eigen::Vector3d point(samples[i].x, samples[i].y, z);
      float vouched = -std::numeric_limits<float>::infinity();
      bool refuted = false;
      for (std::size_t fi = 0; fi < prepared.size(); ++fi) {
        const PreparedFrame& f = prepared[fi];
        const Eigen::Vector3d c = f.camera_from_local * point;
        if (c.z() <= 1e-3) continue;  // behind the camera: it says nothing
        const double u = f.k->fx * c.x() / c.z() + f.k->cx, v = f.k->fy * c.y() / c.z() + f.k->cy;
        if (!(u >= 0 && v >= 0 && u < f.mask->cols && v < f.mask->rows)) continue;
        const int x = int(u), y = int(v);
        if (f.to_mask(y, x) > radius * f.k->fx / c.z() + f.slack_px) {
          refuted = true;
          break;
        }
        if ((*f.mask)(y, x) == 0 || float(f.eye.z()) > z || occluders.hidden(f.eye, point)) continue;
        // The mask says the target is somewhere on this line of sight; the least it shows is
        // the column's side where the line enters it, lower than the sample since the line
        // rises. A camera under a wall whose top the LiDAR has not seen yet sees that wall
        // over the whole column behind: credited at the sample, it raised the fire station's
        // prior from 11.4 m to 21 m once the frames came from round the building.
        const float t = entry[fi * samples.size() + i];
        vouched = std::max(vouched, float(f.eye.z()) + t * (z - float(f.eye.z())));
      }
      if (!refuted) evidence[i] = std::max(evidence[i], vouched);
    }
  }
  // The level that min_samples samples reach (one is noise).
  if (evidence.size() < o.min_samples || o.min_samples == 0) return top;
  std::nth_element(evidence.begin(), evidence.begin() + std::ptrdiff_t(o.min_samples - 1), evidence.end(), std::greater<float>());
  const float reached = evidence[o.min_samples - 1];
  if (const float levels = std::floor((reached - o.observed_top) / o.step); levels >= 1)
    top = o.observed_top + levels * o.step + 0.5F * o.step;
  return std::min(std::max(top, o.observed_top), o.limit);
}

}  // namespace flyco::prediction
