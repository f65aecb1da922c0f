// SPDX-License-Identifier: Apache-2.0
#pragma once
// A* on a local voxel grid (paper, "Planning Framework Overview": the part of the global path
// within the horizon is refined by A* so that every edge lies in free space). The map is asked
// through an interface: a point is passable when the distance field gives at least the drone
// radius plus a margin, and unknown space counts as passable or not by a parameter. The found
// path is shortened by line of sight, checked at half the grid resolution, so each returned edge
// is free along its whole length.
//
// Buffers for `max_cells` are allocated at construction; a search does not allocate.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "flyco/platform/status.hpp"

namespace flyco::planning {

// What the local planner asks of the map (backed by the mapping stage's occupancy map and
// distance field in the runtime; by test maps in the tests).
class LocalMap {
 public:
  virtual ~LocalMap() = default;
  // m to the nearest occupied voxel (capped by the field's range).
  virtual float clearance(const Eigen::Vector3f& p) const = 0;
  // Whether the voxel at p has ever been observed.
  virtual bool known(const Eigen::Vector3f& p) const = 0;
};

struct AstarOptions {
  float resolution = 0.2F;      // m, grid step
  float safe_radius = 0.75F;    // m, the drone radius (0.55 m) plus a margin
  // Within escape_distance of the start or the goal a cell needs only min_radius (the drone's
  // own radius): a drone that drifted into the margin, or a viewpoint close to a wall, can still
  // be left or reached, while the rest of the path keeps the margin.
  float min_radius = 0.55F;     // m
  float escape_distance = 1.0F; // m
  bool unknown_is_free = true;  // treat unobserved space as passable (optimistic, replanned as it is seen)
  float box_margin = 3.0F;      // m, how far the search may leave the start-goal box
  std::size_t max_cells = 1u << 20;  // grid cells the box may hold
};

class GridAstar {
 public:
  explicit GridAstar(AstarOptions options = {});

  // Clearance >= safe_radius (or >= min_radius within escape_distance of `a` or `b`, the ends
  // of the segment or search it is asked for), and known unless unknown_is_free.
  bool passable(const LocalMap& map, const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b) const;
  // Whether the straight segment is passable along its length (sampled every half resolution).
  bool segment_free(const LocalMap& map, const Eigen::Vector3f& a, const Eigen::Vector3f& b) const;

  // Errors: start or goal not passable (inside an obstacle, or unknown when that is not free),
  // non-finite points, the box too large for max_cells, no path inside the box. `path` gets
  // start, the corners of the shortened path, goal.
  platform::Status search(const LocalMap& map, const Eigen::Vector3f& start, const Eigen::Vector3f& goal,
                          std::vector<Eigen::Vector3f>& path);

  std::size_t expanded() const { return expanded_; }  // cells expanded by the last search

 private:
  // The segment a-b checked with the escape zones around `from` and `to`.
  bool segment_clear(const LocalMap& map, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& from,
                     const Eigen::Vector3f& to) const;

  AstarOptions options_;
  std::vector<float> g_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> state_;  // 0 unseen, 1 open, 2 closed, 3 blocked
  std::vector<std::pair<float, std::uint32_t>> heap_;
  std::vector<std::uint32_t> touched_;
  std::vector<Eigen::Vector3f> raw_;
  std::size_t expanded_ = 0;
};

}  // namespace flyco::planning
