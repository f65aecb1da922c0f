// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/request_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <opencv2/imgproc.hpp>

#include "flyco/geometry/farthest_point_sampling.hpp"
#include "flyco/geometry/main_parts.hpp"

namespace flyco::prediction {

using platform::Status;

RequestBuilder::RequestBuilder(RequestBuilderConfig config) : config_(config) {}

double mask_fraction(const perception::SegmentedFrame& frame, std::span<const Eigen::Vector3f> points) {
  if (points.empty() || frame.mask.empty()) return 0;
  const auto projector = frame.view.projector();
  std::size_t inside = 0;
  for (const auto& p : points) {
    cv::Point2f px;
    float depth = 0;
    if (!projector.project(p, px, depth)) continue;
    const int x = std::min(int(px.x), frame.mask.cols - 1), y = std::min(int(px.y), frame.mask.rows - 1);
    if (frame.mask(y, x) != 0) ++inside;
  }
  return double(inside) / double(points.size());
}

namespace {

// The masked crop around the mask's bounding box, long side `side` px, and the intrinsics
// that go with it.
void crop_frame(const perception::SegmentedFrame& f, const RequestBuilderConfig& c, PredictionRequest& out,
                const Normalisation& n) {
  std::vector<cv::Point> on;
  cv::findNonZero(f.mask, on);
  if (on.empty()) return;
  cv::Rect box = cv::boundingRect(on);
  const int mx = int(std::ceil(box.width * c.crop_margin)), my = int(std::ceil(box.height * c.crop_margin));
  box = cv::Rect(box.x - mx, box.y - my, box.width + 2 * mx, box.height + 2 * my) & cv::Rect(0, 0, f.mask.cols, f.mask.rows);
  const double s = double(c.crop_side) / std::max(box.width, box.height);
  const cv::Size size(std::max(1, int(std::lround(box.width * s))), std::max(1, int(std::lround(box.height * s))));
  cv::Mat3b image;
  cv::Mat1b mask;
  cv::resize(f.image(box), image, size, 0, 0, s < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::resize(f.mask(box), mask, size, 0, 0, cv::INTER_NEAREST);
  image.setTo(cv::Scalar::all(0), mask == 0);
  // Pixel centres move with the resize: u' = (u - x0) * s' where s' is the exact ratio per axis.
  const double sx = double(size.width) / box.width, sy = double(size.height) / box.height;
  const auto& k = f.view.intrinsics;
  out.camera.intrinsics = {size.width, size.height, k.fx * sx, k.fy * sy, (k.cx - box.x) * sx, (k.cy - box.y) * sy};
  out.camera.local_from_camera = n.to_local(f.view.world_from_camera);
  out.image = image;
  out.mask = mask;
}

// A frame's mask downscaled to `side` px on its long side, with its camera (a silhouette).
SilhouetteView silhouette(const perception::SegmentedFrame& f, int side, const Normalisation& n) {
  const double s = std::min(1.0, double(side) / std::max(f.mask.cols, f.mask.rows));
  const cv::Size size(std::max(1, int(std::lround(f.mask.cols * s))), std::max(1, int(std::lround(f.mask.rows * s))));
  SilhouetteView v;
  // INTER_AREA then a low threshold: a thin part (a mast, a truss) survives the downscale.
  cv::Mat1b small;
  cv::resize(f.mask, small, size, 0, 0, cv::INTER_AREA);
  cv::threshold(small, v.mask, 0, 255, cv::THRESH_BINARY);
  const double sx = double(size.width) / f.mask.cols, sy = double(size.height) / f.mask.rows;
  const auto& k = f.view.intrinsics;
  v.camera.intrinsics = {size.width, size.height, k.fx * sx, k.fy * sy, k.cx * sx, k.cy * sy};
  v.camera.local_from_camera = n.to_local(f.view.world_from_camera);
  return v;
}

void free_space_grid(const RequestInputs& in, const RequestBuilderConfig& c, const std::vector<Eigen::Vector3f>& local,
                     const Normalisation& n, FreeSpaceGrid& out) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9F), hi = Eigen::Vector3f::Constant(-1e9F);
  for (const auto& p : local) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= c.free_margin;
  hi.array() += c.free_margin;
  const Eigen::Vector3f extent = hi - lo;
  out.cell = extent.maxCoeff() / float(c.free_cells);
  out.origin = lo;
  out.nx = std::min(RequestLimits::kMaxFreeCells, int(std::ceil(extent.x() / out.cell)));
  out.ny = std::min(RequestLimits::kMaxFreeCells, int(std::ceil(extent.y() / out.cell)));
  out.nz = std::min(RequestLimits::kMaxFreeCells, int(std::ceil(extent.z() / out.cell)));
  out.free.assign(std::size_t(out.nx) * out.ny * out.nz, 0);
  const float q = 0.25F * out.cell;
  std::size_t idx = 0;
  for (int k = 0; k < out.nz; ++k) {
    for (int j = 0; j < out.ny; ++j) {
      for (int i = 0; i < out.nx; ++i, ++idx) {
        const Eigen::Vector3f centre = out.origin + out.cell * Eigen::Vector3f(float(i) + 0.5F, float(j) + 0.5F, float(k) + 0.5F);
        bool free = in.is_free(n.to_world(centre));
        for (int corner = 0; corner < 8 && free; ++corner) {
          const Eigen::Vector3f d((corner & 1) ? q : -q, (corner & 2) ? q : -q, (corner & 4) ? q : -q);
          free = in.is_free(n.to_world(Eigen::Vector3f(centre + d)));
        }
        out.free[idx] = free ? 1 : 0;
      }
    }
  }
}

}  // namespace

Status RequestBuilder::build(const RequestInputs& in, PredictionRequest& out, RequestChoice* choice) {
  if (in.target_points.size() < config_.min_points) {
    return Status::error("prediction request: " + std::to_string(in.target_points.size()) + " target points, fewer than " +
                         std::to_string(config_.min_points));
  }
  for (const auto& p : in.target_points) {
    if (!p.allFinite()) return Status::error("prediction request: a target point is not finite");
  }
  std::span<const Eigen::Vector3f> pool = in.target_points;
  if (pool.size() > config_.fps_pool) {
    pool_index_.resize(pool.size());
    std::iota(pool_index_.begin(), pool_index_.end(), std::size_t{0});
    std::mt19937 rng(1);  // the same map gives the same request
    for (std::size_t i = 0; i < config_.fps_pool; ++i)
      std::swap(pool_index_[i], pool_index_[std::uniform_int_distribution<std::size_t>(i, pool.size() - 1)(rng)]);
    pool_points_.clear();
    for (std::size_t i = 0; i < config_.fps_pool; ++i) pool_points_.push_back(in.target_points[pool_index_[i]]);
    pool = pool_points_;
  }
  const geometry::MainPartsStats parts = geometry::keep_main_parts(pool, config_.part_link_m, config_.min_part_share, main_index_);
  if (parts.dropped_points > 0) {
    main_points_.clear();
    for (std::uint32_t i : main_index_) main_points_.push_back(pool[i]);
    pool = main_points_;
  }
  if (pool.size() < config_.min_points) {
    return Status::error("prediction request: " + std::to_string(pool.size()) + " target points in the map's main parts, fewer than " +
                         std::to_string(config_.min_points));
  }
  geometry::farthest_point_sample(pool, config_.sample_count, chosen_, scratch_);
  sampled_.clear();
  for (std::size_t i : chosen_) sampled_.push_back(pool[i]);

  PredictionRequest req;
  req.request_id = in.request_id;
  req.t_sample_ns = in.t_sample_ns;
  if (in.text != nullptr) req.text = in.text->substr(0, RequestLimits::kMaxTextBytes);

  // Eq. 5: centroid and scale (radius about the centroid) of the sampled target.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : sampled_) c += p.cast<double>();
  c /= double(sampled_.size());
  double r = 0;
  for (const auto& p : sampled_) r = std::max(r, (p.cast<double>() - c).norm());
  req.normalisation = {c, std::max(r, 0.05)};
  req.points.reserve(sampled_.size());
  for (const auto& p : sampled_) {
    // The farthest point lands exactly on the unit sphere; rounding must not push it past.
    Eigen::Vector3f l = req.normalisation.to_local(p.cast<double>());
    if (l.norm() > 1.0F) l /= l.norm();
    req.points.push_back(l);
  }
  if (std::isfinite(in.ground_z)) req.ground_z = float((in.ground_z - c.z()) / req.normalisation.scale);

  std::vector<Eigen::Vector3f> observers;
  for (const auto& o : in.observers) {
    if (o.allFinite()) observers.push_back(o);
  }
  if (observers.size() > config_.max_observers) {
    std::vector<std::size_t> keep;
    std::vector<float> scratch;
    geometry::farthest_point_sample(observers, config_.max_observers, keep, scratch);
    std::vector<Eigen::Vector3f> kept;
    for (std::size_t i : keep) kept.push_back(observers[i]);
    observers.swap(kept);
  }
  for (const auto& o : observers) req.observers.push_back(req.normalisation.to_local(o.cast<double>()));

  // The frame with the largest fraction of target points in its mask goes as the image; of the
  // others that see the target, the silhouettes, spread over the views: each next one the
  // frame whose camera stands farthest from those already taken (a visual hull from one place
  // carves nothing behind what that place sees).
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t i = 0; i < in.frames.size(); ++i) {
    const double f = mask_fraction(in.frames[i], sampled_);
    if (f > 0) ranked.emplace_back(f, i);
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  RequestChoice best;
  best.stray_points = parts.dropped_points;
  if (!ranked.empty()) {
    best.frame_index = int(ranked[0].second);
    best.mask_fraction = ranked[0].first;
    crop_frame(in.frames[ranked[0].second], config_, req, req.normalisation);
    const auto camera = [&](std::size_t k) { return in.frames[ranked[k].second].view.world_from_camera.translation(); };
    std::vector<double> to_taken(ranked.size());  // from each candidate's camera to the nearest taken one
    for (std::size_t k = 1; k < ranked.size(); ++k) to_taken[k] = (camera(k) - camera(0)).norm();
    std::vector<bool> taken(ranked.size(), false);
    while (req.silhouettes.size() < config_.silhouettes) {
      std::size_t next = 0;
      for (std::size_t k = 1; k < ranked.size(); ++k)
        if (!taken[k] && (next == 0 || to_taken[k] > to_taken[next])) next = k;  // ties: the larger mask share
      if (next == 0) break;
      taken[next] = true;
      req.silhouettes.push_back(silhouette(in.frames[ranked[next].second], config_.silhouette_side, req.normalisation));
      for (std::size_t k = 1; k < ranked.size(); ++k) to_taken[k] = std::min(to_taken[k], (camera(k) - camera(next)).norm());
    }
  }
  if (in.is_free) free_space_grid(in, config_, req.points, req.normalisation, req.free_space);
  if (choice != nullptr) *choice = best;
  out = std::move(req);
  return Status::ok();
}

}  // namespace flyco::prediction
