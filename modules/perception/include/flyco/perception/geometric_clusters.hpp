// SPDX-License-Identifier: Apache-2.0
#pragma once
// The LiDAR branch of cross-modal refinement (paper, "Cross-modal Refinement", Algorithm 1):
// density-based clustering (DBSCAN, Ester et al.) of the first LiDAR data, clusters labeled
// target when their projection falls inside the first mask, then incremental assignment of new
// points to the nearest cluster within a distance or to a new cluster.
//
// Points are binned into cells (0.2 m by default) and DBSCAN runs on cells: a cell is core when
// its 26-neighbourhood holds at least `min_points` points, clusters are the connected core
// cells plus their border cells. Labels live on cells, so a cluster that the first mask covers
// only in part (a target that touches a neighbour is one connected cluster) is split along the
// mask. A mask makes a cell target only near the target cells so far (ClusterConfig::
// target_reach). Points near the ground plane are ground, never target, so the label cannot creep along
// the ground from the target's base. The ground plane is the take-off plane (z = ground_z);
// a fitted plane comes with the LiDAR-inertial odometry.
//
// Cells are kept in a FixedHashMap allocated at construction.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "flyco/perception/camera_view.hpp"
#include "flyco/platform/fixed_hash_map.hpp"

namespace flyco::perception {

struct ClusterConfig {
  float cell = 0.2F;             // m
  int min_points = 4;            // DBSCAN: points in a cell's neighbourhood to make it core
  int join_cells = 3;            // a new cell joins the nearest labeled cell within this many cells
  // m: a mask alone makes a cell target only within about this of a target cell (at least this,
  // at most twice). A same-looking building behind the target touches it in the image, and a
  // mask that leaks into it there would otherwise take it in as soon as the LiDAR reaches it;
  // one structure is one connected piece, so its new cells lie near its old ones.
  float target_reach = 2.0F;
  float ground_z = 0.0F;         // m, world; the take-off plane
  float ground_margin = 0.3F;    // m; points below ground_z + this are ground
  std::size_t capacity = 1 << 19;  // cells (~20,000 m^2 of surface at 0.2 m)
};

enum class CellLabel : std::uint8_t { kUnknown = 0, kTarget = 1, kOther = 2, kGround = 3 };

// How to label cells from a mask: inside the mask eroded by `margin_px` is target, outside it
// dilated by `margin_px` is other, the band between is left as it was. In the first, prompted
// mask, a part too thin to survive the erosion (a leg, a strut far off) has no band: all of it
// is target.
struct MaskLabelling {
  int margin_px = 3;
};

struct ClusterStats {
  std::size_t cells = 0, clusters = 0, target_cells = 0;
  std::uint32_t full_drops = 0;  // points whose new cell found the table full
};

class GeometricClusters {
 public:
  explicit GeometricClusters(ClusterConfig config = {});

  // DBSCAN over the first LiDAR data, then labels from the first mask: a cluster whose visible
  // cells all project inside the mask is target, one with none inside is other, and one in
  // between is split cell by cell.
  void initialise(std::span<const Eigen::Vector3f> points, const CameraView& view, const cv::Mat1b& mask);

  // Adds points (world): existing cells count them; a new cell takes the label of the nearest
  // labeled cell within join_cells, or, where the frame sees it, the label the mask gives it.
  // `mask` may be empty (no trustworthy mask this frame): new cells then only join.
  void add(std::span<const Eigen::Vector3f> points, const CameraView& view, const cv::Mat1b& mask);

  // Re-labels the cells this frame sees from a corrected mask (re-initialisation).
  void relabel_visible(const CameraView& view, const cv::Mat1b& mask);

  CellLabel label_at(const Eigen::Vector3f& p) const;

  // The target cells this frame sees (occlusion by any other cell tested with a coarse depth
  // buffer), as centres; their splatted mask M_proj; and `covered`, every seen cell splatted:
  // the pixels where the LiDAR has any geometry, the only ones a mask can be checked on.
  void visible_targets(const CameraView& view, std::vector<Eigen::Vector3f>& centres, cv::Mat1b& projected,
                       cv::Mat1b& covered);

  ClusterStats stats() const;
  const ClusterConfig& config() const { return config_; }

 private:
  struct Cell {
    std::int32_t cluster = -1;
    std::uint32_t points = 0;
    CellLabel label = CellLabel::kUnknown;
    std::uint32_t index = 0;  // position in cells_, for per-frame scratch
  };
  bool key_of(const Eigen::Vector3f& p, std::uint64_t& key) const;
  // Counts a point into its cell, creating the cell (ground when low); nullptr when the point
  // is out of range or the table is full.
  Cell* bin(const Eigen::Vector3f& p, std::uint64_t& key, bool& inserted);
  Eigen::Vector3f centre_of(std::uint64_t key) const;
  bool is_ground(const Eigen::Vector3f& p) const { return p.z() < config_.ground_z + config_.ground_margin; }
  // The target's coarse footprint: blocks of target_reach that hold a target cell.
  void mark_target(std::uint64_t key);
  // Whether a block within one of the cell's own holds a target cell.
  bool near_target(std::uint64_t key) const;
  // Label of the nearest labeled (target or other) cell within join_cells, or kUnknown.
  CellLabel nearest_label(std::uint64_t key) const;
  // Which cells this view sees unoccluded, and where (fills visible_, pixel_).
  void compute_visibility(const CameraView& view);
  // Target / other / unchanged for a pixel, from the eroded (or thin, its ridge) and dilated
  // mask (see MaskLabelling).
  CellLabel mask_label(const cv::Point2f& px) const;
  // thin_parts_inside: parts too thin for the erosion are inside whole (the prompted mask only).
  void prepare_mask(const cv::Mat1b& mask, bool thin_parts_inside);

  ClusterConfig config_;
  MaskLabelling labelling_;
  platform::FixedHashMap<Cell> cells_by_key_;
  platform::FixedHashMap<std::uint8_t> target_blocks_;  // see mark_target
  std::vector<std::uint64_t> cells_;  // keys in insertion order
  std::int32_t next_cluster_ = 0;
  std::uint32_t full_drops_ = 0;
  // Scratch reused between frames.
  std::vector<std::uint8_t> visible_;
  std::vector<cv::Point2f> pixel_;
  std::vector<float> depth_;
  cv::Mat1f zbuffer_;
  cv::Mat1b inner_, outer_;
  cv::Mat1f depth_px_, deepest_near_;  // the mask's distance to its outside, and its 3 x 3 maximum
  cv::Mat1b smoothed_, thin_;          // the mask without speckle; its parts too thin for the erosion
  cv::Mat margin_kernel_;  // MaskLabelling's margin as a structuring element
  cv::Mat ridge_kernel_;   // the 3 x 3 neighbourhood a ridge pixel is deepest in
};

}  // namespace flyco::perception
