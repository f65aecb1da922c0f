// SPDX-License-Identifier: Apache-2.0
#include "frontier_explorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flyco::sim_app {
namespace {
constexpr std::int64_t kOffset = std::int64_t(1) << 20;
constexpr float kTile = 8.0F;  // m: parts of the box the grid's window has covered, in xy tiles

float yaw_to(const Eigen::Vector3f& d) { return std::atan2(d.y(), d.x()); }
float pitch_to(const Eigen::Vector3f& d) { return std::atan2(d.z(), d.head<2>().norm()); }
}  // namespace

FrontierExplorer::Key FrontierExplorer::key_of(const Eigen::Vector3f& p) const {
  const Eigen::Vector3i c = (p / config_.bin).array().floor().cast<int>();
  return ((std::int64_t(c.x()) + kOffset) << 42) | ((std::int64_t(c.y()) + kOffset) << 21) | (std::int64_t(c.z()) + kOffset);
}

Eigen::Vector3f FrontierExplorer::centre_of(Key k) const {
  const auto part = [&](int shift) { return float(((k >> shift) & ((std::int64_t(1) << 21) - 1)) - kOffset); };
  return (Eigen::Vector3f(part(42), part(21), part(0)) + Eigen::Vector3f::Constant(0.5F)) * config_.bin;
}

void FrontierExplorer::see(const perception::CameraView& view) {
  if (!view.valid()) return;
  const perception::CameraView::Projector projector = view.projector();
  const Eigen::Vector3f camera = view.world_from_camera.translation().cast<float>();
  for (auto& [key, s] : surfaces_) {
    if (s.seen) continue;
    const Eigen::Vector3f at = s.sum / float(s.cells);
    if ((at - camera).norm() > config_.seen_range || s.outward.dot(camera - at) < 0) continue;
    cv::Point2f pixel;
    float depth = 0;
    if (projector.project(at, pixel, depth)) s.seen = true;
  }
}

void FrontierExplorer::map(const topics::ClearanceGrid& grid, const Eigen::Vector3f& drone) {
  frontiers_.clear();
  const float res = grid.resolution();
  const Eigen::Vector3i& n = grid.size();
  const Eigen::Vector3f& origin = grid.origin();
  // The cells inside the box only.
  const Eigen::Vector3i lo = ((config_.box.min() - origin) / res).array().floor().cast<int>().max(0);
  const Eigen::Vector3i hi = ((config_.box.max() - origin) / res).array().floor().cast<int>().min((n.array() - 1));
  const int step[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        if (!grid.cell_known(x, y, z)) continue;
        const Eigen::Vector3f c = grid.cell_centre(x, y, z);
        const float clearance = grid.clearance(c);
        if (clearance < 0.5F * res) {  // occupied: a surface, unless it is the ground
          if (c.z() < 0.5F) continue;
          Eigen::Vector3f outward = Eigen::Vector3f::Zero();
          for (const auto& s : step) {
            const int a = x + s[0], b = y + s[1], d = z + s[2];
            if (a < 0 || b < 0 || d < 0 || a >= n.x() || b >= n.y() || d >= n.z() || !grid.cell_known(a, b, d)) continue;
            if (grid.clearance(grid.cell_centre(a, b, d)) >= res) outward += Eigen::Vector3f(float(s[0]), float(s[1]), float(s[2]));
          }
          if (outward.isZero()) continue;  // inside a solid
          Surface& surface = surfaces_[key_of(c)];
          surface.sum += c;
          surface.outward += outward;
          ++surface.cells;
          continue;
        }
        if (clearance < config_.free_clearance || c.z() < config_.min_height) continue;
        Eigen::Vector3f towards = Eigen::Vector3f::Zero();
        for (const auto& s : step) {
          const int a = x + s[0], b = y + s[1], d = z + s[2];
          if (a < 0 || b < 0 || d < 0 || a >= n.x() || b >= n.y() || d >= n.z()) continue;
          if (!grid.cell_known(a, b, d) && config_.box.contains(grid.cell_centre(a, b, d)))
            towards += Eigen::Vector3f(float(s[0]), float(s[1]), float(s[2]));
        }
        if (towards.isZero()) continue;
        Frontier& f = frontiers_[key_of(c)];
        f.sum += c;
        f.towards_unknown += towards;
        ++f.cells;
      }
  // The box's tiles whose centre the window holds.
  for (float tx = config_.box.min().x() + 0.5F * kTile; tx < config_.box.max().x() + 0.5F * kTile; tx += kTile)
    for (float ty = config_.box.min().y() + 0.5F * kTile; ty < config_.box.max().y() + 0.5F * kTile; ty += kTile) {
      const Eigen::Vector3f probe(tx, ty, drone.z());
      Eigen::Vector3i cell;
      if (grid.cell_of(probe, cell)) windowed_.insert(key_of({tx, ty, 0}));
    }
}

std::size_t FrontierExplorer::route(const Eigen::Vector3f& drone, const planning::UnreachablePoints& given_up, float given_up_radius,
                                    planning::GlobalPath& out) {
  goals_.clear();
  const auto floor_height = [&](Eigen::Vector3f p) {
    p.z() = std::max(p.z(), config_.min_height);
    return p;
  };
  for (const auto& [key, f] : frontiers_) {
    if (done_frontiers_.count(key) != 0) continue;
    const Eigen::Vector3f at = floor_height(f.sum / float(f.cells));
    if ((at - drone).norm() <= config_.visit_radius) {
      done_frontiers_.insert(key);
      continue;
    }
    goals_.push_back({at, std::clamp(pitch_to(f.towards_unknown), -1.2F, 0.3F), yaw_to(f.towards_unknown), key, 0});
  }
  for (auto& [key, s] : surfaces_) {
    if (s.seen) continue;
    const Eigen::Vector3f centre = s.sum / float(s.cells);
    const Eigen::Vector3f at = floor_height(centre + s.outward.normalized() * config_.view_distance);
    if ((at - drone).norm() <= config_.dwell_radius && ++s.dwell >= config_.dwell_cycles) {
      s.seen = true;  // what the camera could see from there it has had time to see
      continue;
    }
    const Eigen::Vector3f look = centre - at;
    goals_.push_back({at, std::clamp(pitch_to(look), -1.5F, 0.5F), yaw_to(look), key, 1});
  }
  for (float tx = config_.box.min().x() + 0.5F * kTile; tx < config_.box.max().x() + 0.5F * kTile; tx += kTile)
    for (float ty = config_.box.min().y() + 0.5F * kTile; ty < config_.box.max().y() + 0.5F * kTile; ty += kTile) {
      const Key key = key_of({tx, ty, 0});
      if (windowed_.count(key) != 0) continue;
      const Eigen::Vector3f at(tx, ty, std::max(config_.min_height, 0.5F * (config_.box.min().z() + config_.box.max().z())));
      goals_.push_back({at, -0.3F, yaw_to(at - drone), key, 2});
    }
  // Given up by the local planner: done.
  std::erase_if(goals_, [&](const Goal& g) {
    if (!given_up.near(g.at, given_up_radius)) return false;
    if (g.kind == 0) done_frontiers_.insert(g.key);
    if (g.kind == 1) surfaces_[g.key].seen = true;
    if (g.kind == 2) windowed_.insert(g.key);
    return true;
  });
  // Nearest first.
  out.count = 0;
  out.truncated = false;
  Eigen::Vector3f at = drone;
  std::vector<std::uint8_t> used(goals_.size(), 0);
  for (std::size_t n = 0; n < std::min(goals_.size(), config_.max_goals); ++n) {
    std::size_t best = 0;
    float best_d = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < goals_.size(); ++i)
      if (!used[i] && (goals_[i].at - at).squaredNorm() < best_d) best_d = (goals_[i].at - at).squaredNorm(), best = i;
    used[best] = 1;
    const Goal& g = goals_[best];
    out.points[out.count] = {g.at.x(), g.at.y(), g.at.z(), g.pitch, g.yaw, std::int32_t(out.count)};
    ++out.count;
    at = g.at;
  }
  out.truncated = goals_.size() > config_.max_goals;
  return goals_.size();
}

}  // namespace flyco::sim_app
