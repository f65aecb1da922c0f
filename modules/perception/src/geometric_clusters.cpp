// SPDX-License-Identifier: Apache-2.0
#include "flyco/perception/geometric_clusters.hpp"

#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "flyco/mapping/voxel_key.hpp"

namespace flyco::perception {
namespace {

using mapping::VoxelKey;

// The key of the cell `d` cells away from `key`'s; false out of range.
bool neighbour_key(std::uint64_t key, const Eigen::Vector3i& d, std::uint64_t& out) {
  return VoxelKey::pack(VoxelKey::unpack(key) + d, out);
}

template <class Visit>
void for_each_offset(int r, Visit&& visit) {
  for (int dz = -r; dz <= r; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if ((dx | dy | dz) != 0) visit(Eigen::Vector3i(dx, dy, dz));
}

constexpr int kZBufferScale = 4;  // the occlusion test's depth buffer is a quarter resolution
// A thin member's ridge (prepare_mask): DIST_MASK_5 puts an edge neighbour of the outside at 1
// and a corner neighbour at 1.4, so 1.4 leaves out a line two pixels wide or less (noise); the
// slack lets a member that narrows with perspective keep its middle line, while across it the
// depth falls by a whole pixel.
constexpr float kRidgeMinPx = 1.4F;
constexpr float kRidgeSlackPx = 0.5F;

}  // namespace

GeometricClusters::GeometricClusters(ClusterConfig config)
    : config_(config),
      cells_by_key_(config.capacity),
      // A 3 m block holds hundreds of 0.2 m surface cells: a sixteenth is ample.
      target_blocks_(std::max<std::size_t>(config.capacity / 16, 1024)),
      margin_kernel_(cv::getStructuringElement(
          cv::MORPH_ELLIPSE, cv::Size(2 * labelling_.margin_px + 1, 2 * labelling_.margin_px + 1))),
      ridge_kernel_(cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3))) {
  // Per-cell scratch at full capacity: a frame never grows it.
  cells_.reserve(cells_by_key_.capacity());
  visible_.reserve(cells_by_key_.capacity());
  pixel_.reserve(cells_by_key_.capacity());
  depth_.reserve(cells_by_key_.capacity());
}

bool GeometricClusters::key_of(const Eigen::Vector3f& p, std::uint64_t& key) const {
  return VoxelKey::pack(p, config_.cell, key);
}

Eigen::Vector3f GeometricClusters::centre_of(std::uint64_t key) const { return VoxelKey::centre(key, config_.cell); }

void GeometricClusters::mark_target(std::uint64_t key) {
  std::uint64_t block = 0;
  bool inserted = false;
  if (VoxelKey::pack(centre_of(key), config_.target_reach, block)) target_blocks_.insert(block, inserted);
}

bool GeometricClusters::near_target(std::uint64_t key) const {
  std::uint64_t block = 0;
  if (!VoxelKey::pack(centre_of(key), config_.target_reach, block)) return false;
  if (target_blocks_.find(block) != nullptr) return true;
  bool near = false;
  for_each_offset(1, [&](const Eigen::Vector3i& d) {
    std::uint64_t nk = 0;
    near = near || (neighbour_key(block, d, nk) && target_blocks_.find(nk) != nullptr);
  });
  return near;
}

void GeometricClusters::prepare_mask(const cv::Mat1b& mask, bool thin_parts_inside) {
  if (mask.empty() || cv::countNonZero(mask) == 0) {
    inner_.release();
    outer_.release();
    return;
  }
  cv::erode(mask, inner_, margin_kernel_);
  cv::dilate(mask, outer_, margin_kernel_);
  if (!thin_parts_inside) return;
  // Where the mask is narrower than the erosion's kernel the erosion leaves nothing: a truss
  // leg 5-9 px wide at 28 m (the water tower's seed 2, whose every LiDAR cell fell in the band,
  // so the target was never found). Such a member has no band: all of it is inside. It is
  // found by its ridge, the pixels at least as deep (distance to the outside), within
  // kRidgeSlackPx, as every neighbour, no deeper than the margin (deeper: the erosion keeps
  // it), grown back by the margin within the mask. In a wide region the only ridge is its
  // deepest line (towards a corner the depth keeps rising), which is deeper than the margin,
  // so wide masks label as before. The ridge is sought on the mask with its speckle smoothed
  // out (a 5 x 5 median, which keeps a member 3 px wide or more): a boundary pixel flipped
  // on or off makes a little ridge of its own, and would take the band out along every edge.
  cv::medianBlur(mask, smoothed_, 5);
  cv::distanceTransform(smoothed_, depth_px_, cv::DIST_L2, cv::DIST_MASK_5);
  cv::dilate(depth_px_, deepest_near_, ridge_kernel_);
  thin_.create(mask.size());
  const auto margin = float(labelling_.margin_px);
  for (int v = 0; v < mask.rows; ++v) {
    const float* depth = depth_px_.ptr<float>(v);
    const float* deepest = deepest_near_.ptr<float>(v);
    std::uint8_t* thin = thin_.ptr<std::uint8_t>(v);
    for (int u = 0; u < mask.cols; ++u)
      thin[u] = depth[u] >= kRidgeMinPx && depth[u] <= margin + kRidgeSlackPx && depth[u] + kRidgeSlackPx >= deepest[u] ? 255 : 0;
  }
  cv::dilate(thin_, thin_, margin_kernel_);
  cv::bitwise_and(thin_, mask, thin_);
  cv::bitwise_or(inner_, thin_, inner_);
}

CellLabel GeometricClusters::mask_label(const cv::Point2f& px) const {
  if (inner_.empty()) return CellLabel::kUnknown;
  const int u = std::clamp(int(px.x), 0, inner_.cols - 1), v = std::clamp(int(px.y), 0, inner_.rows - 1);
  if (inner_(v, u) != 0) return CellLabel::kTarget;
  if (outer_(v, u) == 0) return CellLabel::kOther;
  return CellLabel::kUnknown;
}

void GeometricClusters::compute_visibility(const CameraView& view) {
  const std::size_t n = cells_.size();
  visible_.assign(n, 0);
  pixel_.resize(n);
  depth_.assign(n, std::numeric_limits<float>::infinity());
  const int zw = std::max(1, view.intrinsics.width / kZBufferScale), zh = std::max(1, view.intrinsics.height / kZBufferScale);
  zbuffer_.create(zh, zw);
  zbuffer_.setTo(std::numeric_limits<float>::infinity());
  const float f = float(view.intrinsics.fx);
  // Pass 1: splat every cell's depth (its footprint, at a quarter resolution).
  const CameraView::Projector projector = view.projector();
  for (std::size_t i = 0; i < n; ++i) {
    if (!projector.project(centre_of(cells_[i]), pixel_[i], depth_[i])) {
      depth_[i] = std::numeric_limits<float>::infinity();
      continue;
    }
    const int r = std::max(0, int(0.5F * f * config_.cell / depth_[i] / kZBufferScale));
    const int cu = int(pixel_[i].x) / kZBufferScale, cv = int(pixel_[i].y) / kZBufferScale;
    for (int v = std::max(0, cv - r); v <= std::min(zh - 1, cv + r); ++v)
      for (int u = std::max(0, cu - r); u <= std::min(zw - 1, cu + r); ++u) zbuffer_(v, u) = std::min(zbuffer_(v, u), depth_[i]);
  }
  // Pass 2: a cell is seen when nothing is more than two cells in front of it.
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(depth_[i])) continue;
    const int u = std::min(zw - 1, int(pixel_[i].x) / kZBufferScale), v = std::min(zh - 1, int(pixel_[i].y) / kZBufferScale);
    visible_[i] = depth_[i] <= zbuffer_(v, u) + 2.0F * config_.cell ? 1 : 0;
  }
}

GeometricClusters::Cell* GeometricClusters::bin(const Eigen::Vector3f& p, std::uint64_t& key, bool& inserted) {
  if (!key_of(p, key)) return nullptr;
  Cell* c = cells_by_key_.insert(key, inserted);
  if (c == nullptr) {
    ++full_drops_;
    return nullptr;
  }
  ++c->points;
  if (inserted) {
    c->index = std::uint32_t(cells_.size());
    cells_.push_back(key);
    if (is_ground(centre_of(key))) c->label = CellLabel::kGround;
  }
  return c;
}

void GeometricClusters::initialise(std::span<const Eigen::Vector3f> points, const CameraView& view,
                                   const cv::Mat1b& mask) {
  // Bin the points into cells.
  for (const Eigen::Vector3f& p : points) {
    std::uint64_t key = 0;
    bool inserted = false;
    bin(p, key, inserted);
  }
  // DBSCAN on the non-ground cells: density is the points in a cell's 26-neighbourhood.
  auto neighbourhood_points = [&](std::uint64_t key) {
    std::uint32_t total = cells_by_key_.find(key)->points;
    for_each_offset(1, [&](const Eigen::Vector3i& d) {
      std::uint64_t nk = 0;
      if (!neighbour_key(key, d, nk)) return;
      const Cell* n = cells_by_key_.find(nk);
      if (n != nullptr && n->label != CellLabel::kGround) total += n->points;
    });
    return total;
  };
  std::vector<std::uint8_t> core(cells_.size(), 0);
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const Cell& c = *cells_by_key_.find(cells_[i]);
    core[i] = c.label != CellLabel::kGround && neighbourhood_points(cells_[i]) >= std::uint32_t(config_.min_points);
  }
  std::vector<std::uint64_t> frontier;
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    Cell& seed = *cells_by_key_.find(cells_[i]);
    if (!core[i] || seed.cluster >= 0) continue;
    const std::int32_t id = next_cluster_++;
    seed.cluster = id;
    frontier.assign(1, cells_[i]);
    while (!frontier.empty()) {
      const std::uint64_t key = frontier.back();
      frontier.pop_back();
      for_each_offset(1, [&](const Eigen::Vector3i& d) {
        std::uint64_t nk = 0;
        if (!neighbour_key(key, d, nk)) return;
        Cell* n = cells_by_key_.find(nk);
        if (n == nullptr || n->cluster >= 0 || n->label == CellLabel::kGround) return;
        n->cluster = id;                            // core or border: both join
        if (core[n->index]) frontier.push_back(nk);  // only core cells expand
      });
    }
  }
  // Labels from the first mask, cluster by cluster.
  compute_visibility(view);
  // The first mask comes from the user's prompt, which starts the model over clean: its thin
  // parts are the target's own. Later masks may leak, and a leak into a look-alike is thin
  // where it starts, so they keep the band everywhere (tests/scenario/test_perception_ablation).
  prepare_mask(mask, true);
  std::vector<std::uint32_t> inside(std::size_t(next_cluster_), 0), outside(std::size_t(next_cluster_), 0);
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const Cell& c = *cells_by_key_.find(cells_[i]);
    if (c.cluster < 0 || !visible_[i]) continue;
    const CellLabel l = mask_label(pixel_[i]);
    if (l == CellLabel::kTarget) ++inside[std::size_t(c.cluster)];
    if (l == CellLabel::kOther) ++outside[std::size_t(c.cluster)];
  }
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    Cell& c = *cells_by_key_.find(cells_[i]);
    if (c.label == CellLabel::kGround) continue;
    if (c.cluster < 0) {  // noise: only what the mask says directly
      if (visible_[i]) c.label = mask_label(pixel_[i]);
      continue;
    }
    const double in = inside[std::size_t(c.cluster)], out = outside[std::size_t(c.cluster)];
    if (in + out == 0) continue;
    const double share = in / (in + out);
    if (share >= 0.9) {
      c.label = CellLabel::kTarget;
    } else if (share <= 0.1) {
      c.label = CellLabel::kOther;
    } else if (visible_[i]) {  // a cluster the mask covers in part: split along the mask
      c.label = mask_label(pixel_[i]);
    }
  }
  // Cells of a split cluster that fell in the mask's uncertain band take their nearest
  // neighbour's side.
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    Cell& c = *cells_by_key_.find(cells_[i]);
    if (c.cluster >= 0 && c.label == CellLabel::kUnknown) c.label = nearest_label(cells_[i]);
    if (c.label == CellLabel::kTarget) mark_target(cells_[i]);
  }
}

CellLabel GeometricClusters::nearest_label(std::uint64_t key) const {
  CellLabel best = CellLabel::kUnknown;
  int best_d2 = std::numeric_limits<int>::max();
  for_each_offset(config_.join_cells, [&](const Eigen::Vector3i& d) {
    const int d2 = d.squaredNorm();
    if (d2 >= best_d2) return;
    std::uint64_t nk = 0;
    if (!neighbour_key(key, d, nk)) return;
    const Cell* n = cells_by_key_.find(nk);
    if (n == nullptr || (n->label != CellLabel::kTarget && n->label != CellLabel::kOther)) return;
    best = n->label;
    best_d2 = d2;
  });
  return best;
}

void GeometricClusters::add(std::span<const Eigen::Vector3f> points, const CameraView& view, const cv::Mat1b& mask) {
  prepare_mask(mask, false);
  const bool seeing = view.valid();
  const CameraView::Projector projector = view.projector();
  for (const Eigen::Vector3f& p : points) {
    std::uint64_t key = 0;
    bool inserted = false;
    Cell* c = bin(p, key, inserted);
    if (c == nullptr || c->label != CellLabel::kUnknown) continue;
    // A new (or still undecided) cell: the nearest cluster's label and the mask must agree
    // where both speak; either alone decides.
    const CellLabel joined = nearest_label(key);
    cv::Point2f px;
    float depth = 0;
    const CellLabel seen = seeing && projector.project(centre_of(key), px, depth) ? mask_label(px) : CellLabel::kUnknown;
    if (joined == CellLabel::kUnknown) {
      // Far from the target, the mask's word is not enough (ClusterConfig::target_reach): the
      // cell stays undecided until the target grows up to it.
      if (seen != CellLabel::kTarget || near_target(key)) c->label = seen;
    } else if (seen == CellLabel::kUnknown || seen == joined) {
      c->label = joined;
    }
    if (c->label == CellLabel::kTarget) mark_target(key);
    if (c->cluster < 0) c->cluster = next_cluster_++;
  }
}

void GeometricClusters::relabel_visible(const CameraView& view, const cv::Mat1b& mask) {
  prepare_mask(mask, false);
  if (inner_.empty()) return;  // an empty mask corrects nothing
  compute_visibility(view);
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if (!visible_[i]) continue;
    Cell& c = *cells_by_key_.find(cells_[i]);
    if (c.label == CellLabel::kGround) continue;
    const CellLabel l = mask_label(pixel_[i]);
    if (l == CellLabel::kUnknown || l == c.label) continue;
    if (l == CellLabel::kTarget) {
      if (!near_target(cells_[i])) continue;  // as in add(): a corrected mask may leak too
      mark_target(cells_[i]);
    }
    c.label = l;
  }
}

CellLabel GeometricClusters::label_at(const Eigen::Vector3f& p) const {
  std::uint64_t key = 0;
  if (!key_of(p, key)) return CellLabel::kUnknown;
  const Cell* c = cells_by_key_.find(key);
  if (c == nullptr) return is_ground(p) ? CellLabel::kGround : CellLabel::kUnknown;
  return c->label;
}

void GeometricClusters::visible_targets(const CameraView& view, std::vector<Eigen::Vector3f>& centres,
                                        cv::Mat1b& projected, cv::Mat1b& covered) {
  centres.clear();
  projected.create(view.intrinsics.height, view.intrinsics.width);
  projected.setTo(0);
  covered.create(view.intrinsics.height, view.intrinsics.width);
  covered.setTo(0);
  compute_visibility(view);
  const float f = float(view.intrinsics.fx);
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if (!visible_[i]) continue;
    // The cell's footprint: a square as wide as the cell at its depth, so neighbours tile.
    const int h = std::max(1, int(0.5F * f * config_.cell / depth_[i] + 0.5F));
    const cv::Point c(int(pixel_[i].x), int(pixel_[i].y));
    cv::rectangle(covered, c - cv::Point(h, h), c + cv::Point(h, h), cv::Scalar(255), cv::FILLED);
    if (cells_by_key_.find(cells_[i])->label != CellLabel::kTarget) continue;
    centres.push_back(centre_of(cells_[i]));
    cv::rectangle(projected, c - cv::Point(h, h), c + cv::Point(h, h), cv::Scalar(255), cv::FILLED);
  }
}

ClusterStats GeometricClusters::stats() const {
  ClusterStats s;
  s.cells = cells_.size();
  s.clusters = std::size_t(next_cluster_);
  s.full_drops = full_drops_;
  cells_by_key_.for_each([&](std::uint64_t, const Cell& c) { s.target_cells += c.label == CellLabel::kTarget; });
  return s;
}

}  // namespace flyco::perception
