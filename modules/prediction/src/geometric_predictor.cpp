// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/geometric_predictor.hpp"

#include "flyco/prediction/point_surface.hpp"
#include "masked_top.hpp"
#include "point_buckets.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <chrono>
#include <random>

namespace flyco::prediction {

using platform::Status;

namespace {

constexpr float kBoxLimit = 3.0F;  // normalised; the response codec's range is +-4
// m: the closure memory's cells (a quarter of the 2 m opening: finer than any grid's cells).
constexpr double kClosureMemoryCell = 0.25;
// Between the levels masked_top looks at (normalised: a fortieth of the target's radius).
constexpr float kMaskedTopStep = 0.025F;
// GeometricPredictorConfig::depth_by_consensus: what the views said of a cell's hidden depth.
constexpr std::uint8_t kTooDeep = 1, kNotTooDeep = 2;

// Entry parameter of the segment a + t (b - a), t in [0, 1], into the box; false if it misses.
bool clip_to_box(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                 float& t0) {
  float enter = 0, leave = 1;
  for (int axis = 0; axis < 3; ++axis) {
    const float d = b[axis] - a[axis];
    if (std::abs(d) < 1e-9F) {
      if (a[axis] < lo[axis] || a[axis] > hi[axis]) return false;
      continue;
    }
    float t1 = (lo[axis] - a[axis]) / d, t2 = (hi[axis] - a[axis]) / d;
    if (t1 > t2) std::swap(t1, t2);
    enter = std::max(enter, t1);
    leave = std::min(leave, t2);
  }
  t0 = enter;
  return enter <= leave;
}

// The solid at `factor` times the cell size: a coarse cell is solid when any of its fine ones is.
void pool(const VoxelGrid& in, int factor, VoxelGrid& out) {
  out.reset(in.origin, in.cell * float(factor), (in.nx + factor - 1) / factor, (in.ny + factor - 1) / factor,
            (in.nz + factor - 1) / factor);
  for (int k = 0; k < in.nz; ++k) {
    for (int j = 0; j < in.ny; ++j) {
      for (int i = 0; i < in.nx; ++i) {
        if (in.at(i, j, k) != 0) out.at(i / factor, j / factor, k / factor) = 1;
      }
    }
  }
}

// Local thickness of a mask: per mask pixel, the radius (px) of the largest disk inside the
// mask that covers it, at powers of two. Unlike the distance to the mask's edge it does not
// drop near the outline of a wide body, only on parts that are thin as a whole.
cv::Mat1f local_thickness(const cv::Mat1b& mask) {
  cv::Mat1f inner;
  cv::distanceTransform(mask, inner, cv::DIST_L2, 3);
  cv::Mat1f thickness(mask.size(), 0.0F);
  double largest = 0;
  cv::minMaxLoc(inner, nullptr, &largest);
  for (float r = 1; r <= float(largest); r *= 2) {
    // Pixels within r of a centre whose own disk has radius >= r.
    cv::Mat1b not_centre;
    cv::compare(inner, r, not_centre, cv::CMP_LT);
    cv::Mat1f to_centre;
    cv::distanceTransform(not_centre, to_centre, cv::DIST_L2, 3);
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        if (mask(y, x) != 0 && to_centre(y, x) <= r) thickness(y, x) = r;
      }
    }
  }
  return thickness;
}

}  // namespace

GeometricPredictor::GeometricPredictor(GeometricPredictorConfig config)
    : config_(config), closure_memory_(kClosureMemoryCell, config.closure_hold),
      rise_persistence_(config.rise_persistence) {}

GeometricPredictor::Footprint GeometricPredictor::footprint(const PredictionRequest& r) {
  Footprint f;
  std::vector<cv::Point2f> xy;
  for (const auto& p : r.points) {
    xy.emplace_back(p.x(), p.y());
    f.bottom = std::min(f.bottom, p.z());
    f.top = std::max(f.top, p.z());
  }
  if (std::isfinite(r.ground_z)) f.bottom = std::min(f.bottom, r.ground_z);
  cv::convexHull(xy, f.hull);
  return f;
}

void GeometricPredictor::build_prior(const Footprint& f) {
  const float slack = 0.75F * solid_.cell;  // a cell whose centre is this close to the hull counts
  for (int j = 0; j < solid_.ny; ++j) {
    for (int i = 0; i < solid_.nx; ++i) {
      const Eigen::Vector3f c = solid_.centre(i, j, 0);
      if (cv::pointPolygonTest(f.hull, cv::Point2f(c.x(), c.y()), true) < -slack) continue;
      for (int k = 0; k < solid_.nz; ++k) {
        const float z = solid_.centre(i, j, k).z();
        if (z >= f.bottom - 0.5F * solid_.cell && z <= f.top + 0.5F * solid_.cell) {
          solid_.at(i, j, k) = 1;
          ++stats_.prior_cells;
        }
      }
    }
  }
}

void GeometricPredictor::carve_free_space(const PredictionRequest& r, float spacing) {
  // The observed surface, closed up: rays may not pass between samples of one wall.
  const float radius = std::max(solid_.cell, 0.75F * spacing);
  const int reach = int(std::ceil(radius / solid_.cell));
  std::vector<Eigen::Vector3i> ball;
  for (int dz = -reach; dz <= reach; ++dz) {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        if (float(dx * dx + dy * dy + dz * dz) * solid_.cell * solid_.cell <= radius * radius + 1e-6F) ball.emplace_back(dx, dy, dz);
      }
    }
  }
  occluder_.reset(solid_.origin, solid_.cell, solid_.nx, solid_.ny, solid_.nz);
  for (int k = 0; k < solid_.nz; ++k) {
    for (int j = 0; j < solid_.ny; ++j) {
      for (int i = 0; i < solid_.nx; ++i) {
        if (observed_.at(i, j, k) == 0) continue;
        for (const auto& o : ball) {
          if (occluder_.inside(i + o.x(), j + o.y(), k + o.z())) occluder_.at(i + o.x(), j + o.y(), k + o.z()) = 1;
        }
      }
    }
  }
  free_.reset(solid_.origin, solid_.cell, solid_.nx, solid_.ny, solid_.nz);
  const Eigen::Vector3f lo = solid_.origin;
  const Eigen::Vector3f hi = lo + solid_.cell * Eigen::Vector3f(float(solid_.nx), float(solid_.ny), float(solid_.nz));
  const float step = 0.5F * solid_.cell;
  const float stop_short = radius + solid_.cell;  // the ray's own end lies in the dilated surface
  std::vector<std::size_t> path;
  for (const auto& o : r.observers) {
    for (const auto& p : r.points) {
      const float length = (p - o).norm();
      if (length <= stop_short) continue;
      float t0 = 0;
      if (!clip_to_box(o, p, lo, hi, t0)) continue;
      ++stats_.rays;
      const Eigen::Vector3f dir = (p - o) / length;
      path.clear();
      bool blocked = false;
      for (float t = t0 * length; t < length - stop_short; t += step) {
        const Eigen::Vector3i c = solid_.cell_of(o + t * dir);
        if (!solid_.inside(c.x(), c.y(), c.z())) continue;
        if (occluder_.at(c.x(), c.y(), c.z()) != 0) {
          blocked = true;
          break;
        }
        const std::size_t idx = solid_.index(c.x(), c.y(), c.z());
        if (path.empty() || path.back() != idx) path.push_back(idx);
      }
      if (blocked) {
        ++stats_.rays_blocked;
        continue;
      }
      for (std::size_t idx : path) free_.value[idx] = 1;
    }
  }
}

void GeometricPredictor::carve_silhouette(const PredictionRequest& r, const RequestCamera& camera, const cv::Mat1b& mask,
                                          float spacing) {
  if (mask.empty()) return;
  // Distance of every pixel to the nearest mask pixel (outside), and to the nearest non-mask
  // pixel (inside: the silhouette's local half-width).
  cv::Mat1b outside;
  cv::compare(mask, 0, outside, cv::CMP_EQ);
  cv::Mat1f to_mask;
  cv::distanceTransform(outside, to_mask, cv::DIST_L2, 3);
  const cv::Mat1f half_width = local_thickness(mask);
  const Eigen::Isometry3d camera_from_local = camera.local_from_camera.inverse(Eigen::Isometry);
  const auto& k = camera.intrinsics;
  // The observed surface's depth in this view: the request points splatted, nearest wins.
  cv::Mat1f front(mask.size(), std::numeric_limits<float>::infinity());
  for (const auto& p : r.points) {
    const Eigen::Vector3d c = camera_from_local * p.cast<double>();
    if (c.z() <= 1e-3) continue;
    const double u = k.fx * c.x() / c.z() + k.cx, v = k.fy * c.y() / c.z() + k.cy;
    const int radius = int(std::ceil(1.5 * spacing * k.fx / c.z()));
    const int u0 = int(u), v0 = int(v);
    for (int y = std::max(0, v0 - radius); y <= std::min(mask.rows - 1, v0 + radius); ++y) {
      for (int x = std::max(0, u0 - radius); x <= std::min(mask.cols - 1, u0 + radius); ++x) {
        front(y, x) = std::min(front(y, x), float(c.z()));
      }
    }
  }
  // Observed cells are never carved, so unobserved ones can be judged by their centres
  // (half a cell of slack) without opening holes in thin observed parts.
  const double cell_radius = 0.5 * solid_.cell;
  const double slack = std::max(0.5, config_.silhouette_margin_px * double(mask.cols) / 252.0);
  for (int kk = 0; kk < solid_.nz; ++kk) {
    for (int j = 0; j < solid_.ny; ++j) {
      for (int i = 0; i < solid_.nx; ++i) {
        std::uint8_t& s = solid_.at(i, j, kk);
        if (s == 0 || observed_.at(i, j, kk) != 0) continue;
        const Eigen::Vector3d c = camera_from_local * solid_.centre(i, j, kk).cast<double>();
        if (c.z() <= cell_radius) continue;  // behind or at the camera: unknown
        const double u = k.fx * c.x() / c.z() + k.cx, v = k.fy * c.y() / c.z() + k.cy;
        if (!(u >= 0 && v >= 0 && u < mask.cols && v < mask.rows)) continue;  // outside the view: unknown
        const int x = int(u), y = int(v);
        const double px_per_unit = k.fx / c.z();
        // Visual hull: away from the mask, not target.
        if (to_mask(y, x) > cell_radius * px_per_unit + slack) {
          s = 0;
          ++stats_.silhouette_carved;
          continue;
        }
        // As deep as wide: hidden volume behind the observed surface reaches at most
        // depth_per_width times the silhouette's local width there. A wall stays a solid
        // block; a blade or a truss member stays a blade.
        const float z_front = front(y, x);
        if (!std::isfinite(z_front)) continue;
        const double width = 2.0 * double(half_width(y, x)) / px_per_unit;
        const bool too_deep = c.z() - z_front > config_.depth_per_width * width + solid_.cell;
        if (config_.depth_by_consensus) {
          // Voted on: carved after every view, if some view found it too deep and none did not.
          depth_vote_.at(i, j, kk) |= too_deep ? kTooDeep : kNotTooDeep;
        } else if (too_deep) {
          s = 0;
          ++stats_.depth_carved;
        }
      }
    }
  }
}

void GeometricPredictor::carve_mapped_free_space(const FreeSpaceGrid& f) {
  if (f.empty()) return;
  for (int k = 0; k < solid_.nz; ++k) {
    for (int j = 0; j < solid_.ny; ++j) {
      for (int i = 0; i < solid_.nx; ++i) {
        std::uint8_t& s = solid_.at(i, j, k);
        if (s == 0) continue;
        const Eigen::Vector3f g = (solid_.centre(i, j, k) - f.origin) / f.cell;
        const int a = int(std::floor(g.x())), b = int(std::floor(g.y())), c = int(std::floor(g.z()));
        if (a < 0 || b < 0 || c < 0 || a >= f.nx || b >= f.ny || c >= f.nz) continue;
        if (f.free[(std::size_t(c) * f.ny + b) * f.nx + a] != 0) {
          s = 0;
          ++stats_.map_free_carved;
        }
      }
    }
  }
}

void GeometricPredictor::remove_floaters() {
  std::vector<std::int32_t>& label = label_;
  label.assign(solid_.value.size(), -1);
  std::vector<std::size_t>& stack = stack_;
  struct Component {
    std::size_t cells = 0;
    bool observed = false;
  };
  std::vector<Component> parts;
  std::size_t total = 0;
  for (std::size_t start = 0; start < solid_.value.size(); ++start) {
    if (solid_.value[start] == 0 || label[start] >= 0) continue;
    Component part;
    const auto id = std::int32_t(parts.size());
    stack.assign(1, start);
    label[start] = id;
    while (!stack.empty()) {
      const std::size_t idx = stack.back();
      stack.pop_back();
      ++part.cells;
      part.observed = part.observed || observed_.value[idx] != 0;
      solid_.for_each_face_neighbour(idx, [&](std::size_t m) {
        if (solid_.value[m] != 0 && label[m] < 0) {
          label[m] = id;
          stack.push_back(m);
        }
      });
    }
    total += part.cells;
    parts.push_back(part);
  }
  for (std::size_t idx = 0; idx < solid_.value.size(); ++idx) {
    if (label[idx] < 0) continue;
    const Component& part = parts[std::size_t(label[idx])];
    if (!part.observed && double(part.cells) < config_.floater_share * double(total)) {
      solid_.value[idx] = 0;
      ++stats_.floaters_removed;
    }
  }
}

float GeometricPredictor::snap_radius(float cell, float spacing) const {
  // The neighbourhood spans several observed samples (the request holds at most 2048, about
  // a metre apart on a building), or a plane is rarely found between them.
  return std::max(2.0F * cell, config_.snap_radius_spacings * spacing);
}

void GeometricPredictor::snap_to_observed(const PredictionRequest& r, const PointBuckets& observed, std::span<Eigen::Vector3f> points,
                                          float cell) const {
  std::vector<std::uint32_t> near;
  for (auto& v : points) {
    near.clear();
    observed.for_each_within(v, [&](std::uint32_t i) {
      near.push_back(i);
      return true;
    });
    if (near.size() < 4) continue;
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (std::uint32_t i : near) mean += r.points[i];
    mean /= float(near.size());
    Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
    for (std::uint32_t i : near) cov += (r.points[i] - mean) * (r.points[i] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(cov);
    const auto& ev = eig.eigenvalues();  // ascending
    if (!(ev(0) < 0.2F * ev(1))) continue;  // not a plane: a corner, an edge, a thin member
    const Eigen::Vector3f normal = eig.eigenvectors().col(0);
    const float offset = (v - mean).dot(normal);
    v -= std::clamp(offset, -cell, cell) * normal;
  }
}

void GeometricPredictor::snap_mesh_to_observed(const PredictionRequest& r, const PointBuckets& observed, SolidMesh& mesh,
                                               float cell) const {
  const std::vector<Eigen::Vector3f> before = mesh.vertices;
  snap_to_observed(r, observed, mesh.vertices, cell);
  // Projecting onto a plane can flatten a triangle or bring two vertices together (a wall's
  // top vertices stacked under a roof land on the same roof point), and the response's 16-bit
  // coordinates then merge them: the planner's mesh check refuses such a mesh. Triangles that
  // come out thinner than a twentieth of a cell keep their vertices where the mesher put them;
  // a restored vertex can spoil a neighbour, hence the rounds, until one restores nothing
  // (a restored vertex stays restored, so that comes). Four rounds were not always enough: on
  // the fire station (seed 1) six thin triangles were left at 56 s, and the planner refused
  // such predictions.
  const float min_edge = 0.05F * cell, min_area = 0.5F * min_edge * cell;
  const auto spoilt = [&](const std::array<std::uint32_t, 3>& t) {
    const Eigen::Vector3f& a = mesh.vertices[t[0]];
    const Eigen::Vector3f& b = mesh.vertices[t[1]];
    const Eigen::Vector3f& c = mesh.vertices[t[2]];
    return std::min({(b - a).norm(), (c - b).norm(), (a - c).norm()}) < min_edge || 0.5F * (b - a).cross(c - a).norm() < min_area;
  };
  for (bool restored = true; restored;) {
    restored = false;
    for (const auto& t : mesh.triangles) {
      if (!spoilt(t)) continue;
      for (std::uint32_t v : t) {
        restored = restored || mesh.vertices[v] != before[v];
        mesh.vertices[v] = before[v];
      }
    }
  }
}

void GeometricPredictor::mark_seen_but_empty(const PredictionRequest& r, const SolidMesh& mesh, float spacing,
                                             std::vector<std::uint8_t>& contradicted) {
  contradicted.assign(mesh.vertices.size(), 0);
  // Cells within 1.5 spacings of an observed point: a surface there was seen.
  near_observed_.reset(solid_.origin, solid_.cell, solid_.nx, solid_.ny, solid_.nz);
  const int reach = int(std::ceil(1.5F * spacing / solid_.cell));
  for (const auto& p : r.points) {
    const Eigen::Vector3i c = solid_.cell_of(p);
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          if (near_observed_.inside(c.x() + dx, c.y() + dy, c.z() + dz)) near_observed_.at(c.x() + dx, c.y() + dy, c.z() + dz) = 1;
        }
  }
  auto observed_near = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3i c = solid_.cell_of(p);
    return near_observed_.get(c.x(), c.y(), c.z()) != 0;
  };
  const float range = float(config_.observer_range / r.normalisation.scale);
  const float sin_lo = float(std::sin(config_.observer_min_elevation_deg * M_PI / 180.0));
  const float sin_hi = float(std::sin(config_.observer_max_elevation_deg * M_PI / 180.0));
  const float step = solid_.cell;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3f& p = mesh.vertices[v];
    if (observed_near(p)) continue;
    for (const auto& o : r.observers) {
      const Eigen::Vector3f to_observer = o - p;
      const float distance = to_observer.norm();
      if (distance > range || distance < 1e-6F) continue;
      const float sin_elevation = -to_observer.z() / distance;  // of p as the sensor sees it
      if (sin_elevation < sin_lo || sin_elevation > sin_hi) continue;
      const Eigen::Vector3f d = to_observer / distance;
      bool blocked = false;
      for (float t = 1.5F * step; t < distance; t += step) {
        const Eigen::Vector3i c = solid_.cell_of(p + t * d);
        if (!solid_.inside(c.x(), c.y(), c.z())) break;  // left the box: nothing more in the way
        if (solid_.at(c.x(), c.y(), c.z()) != 0) {
          blocked = true;
          break;
        }
      }
      if (!blocked) {
        // In the sensor's line of sight and range, yet nothing was observed there.
        contradicted[v] = 1;
        ++stats_.seen_but_empty;
        break;
      }
    }
  }
}

void GeometricPredictor::fill_cavities() { stats_.cavity_filled += fill_enclosed_cavities(solid_, reached_, stack_); }

void GeometricPredictor::densify(const PredictionRequest& r, const SolidMesh& mesh, const std::vector<std::uint8_t>& contradicted,
                                 PredictedSurface& out) const {
  DensifyOptions options;
  options.rho = float(config_.rho_min / r.normalisation.scale);
  options.ground_z = r.ground_z;
  options.ground_band = 1.01F * solid_.cell;
  options.seed = config_.seed;
  options.skip_vertices = &contradicted;
  densify_surface(r.points, mesh, options, out.points);  // observed parts do not move
}

Status GeometricPredictor::predict(const PredictionRequest& r, PredictedSurface& out) {
  stats_ = {};
  if (r.points.size() < 16) return Status::error("geometric predictor: " + std::to_string(r.points.size()) + " points, need 16");
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9F), hi = Eigen::Vector3f::Constant(-1e9F);
  for (const auto& p : r.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // The prior's footprint, up to where the frames' masks show the target above the observed
  // top (masked_top.hpp: an inverted LiDAR does not see a water tower's tank from its legs).
  Footprint prior = footprint(r);
  if (config_.rise_to_masks) {
    std::vector<MaskedFrame> frames{{&r.camera, &r.mask}};
    for (const auto& v : r.silhouettes) frames.push_back({&v.camera, &v.mask});
    MaskedTopOptions o;
    o.observed_top = prior.top;
    o.limit = kBoxLimit - config_.box_margin;
    o.step = kMaskedTopStep;
    o.margin_px = config_.silhouette_margin_px;
    const float shown = masked_top(frames, prior.hull, r.points, o);
    // In world heights: each request has its own normalisation.
    const auto world_z = [&](float z) { return r.normalisation.to_world(Eigen::Vector3f(0, 0, z)).z(); };
    const double admitted = rise_persistence_.admit(r.request_id, world_z(prior.top), world_z(shown));
    const float admitted_top = r.normalisation.to_local(Eigen::Vector3d(r.normalisation.centroid.x(), r.normalisation.centroid.y(), admitted)).z();
    const float observed_top = prior.top;
    prior.top = std::max(observed_top, std::min(shown, admitted_top));
    stats_.masked_rise = prior.top - hi.z();
    stats_.masked_rise_held = shown - prior.top;
    hi.z() = std::max(hi.z(), prior.top);
  }
  lo.array() -= config_.box_margin;
  hi.array() += config_.box_margin;
  if (std::isfinite(r.ground_z)) lo.z() = std::max(r.ground_z, -kBoxLimit);  // nothing below ground
  lo = lo.cwiseMax(Eigen::Vector3f::Constant(-kBoxLimit));
  hi = hi.cwiseMin(Eigen::Vector3f::Constant(kBoxLimit));
  const Eigen::Vector3f extent = hi - lo;
  // As fine as the cell budget allows: a long thin target (a mast, a turbine) gets finer cells
  // than a cube-shaped one of the same size.
  const float by_budget = std::cbrt(extent.prod() / float(config_.max_cells));
  const float cell = std::max({by_budget, extent.maxCoeff() / float(config_.max_cells_per_axis),
                               float(config_.min_cell / r.normalisation.scale)});
  const Eigen::Vector3i n = (extent / cell).array().ceil().cast<int>().cwiseMax(1);
  stats_.cells[0] = n.x();
  stats_.cells[1] = n.y();
  stats_.cells[2] = n.z();
  stats_.cell = cell;
  solid_.reset(lo, cell, n.x(), n.y(), n.z());
  observed_.reset(lo, cell, n.x(), n.y(), n.z());
  for (const auto& p : r.points) {
    const Eigen::Vector3i c = observed_.cell_of(p);
    if (observed_.inside(c.x(), c.y(), c.z()) && observed_.at(c.x(), c.y(), c.z()) == 0) {
      observed_.at(c.x(), c.y(), c.z()) = 1;
      ++stats_.observed_cells;
    }
  }
  // Sample spacing from the observed area: each observed cell holds about cell^2 of surface.
  const float spacing = std::sqrt(float(stats_.observed_cells) * cell * cell / float(r.points.size()));

  using Clock = std::chrono::steady_clock;
  auto lap = [t = Clock::now()]() mutable {
    const auto now = Clock::now();
    const float ms = std::chrono::duration<float, std::milli>(now - t).count();
    t = now;
    return ms;
  };
  build_prior(prior);
  stats_.ms_prior = lap();
  carve_free_space(r, spacing);
  stats_.ms_free_space = lap();
  for (std::size_t i = 0; i < solid_.value.size(); ++i) {
    if (solid_.value[i] != 0 && free_.value[i] != 0) {
      solid_.value[i] = 0;
      ++stats_.free_carved;
    }
  }
  carve_mapped_free_space(r.free_space);
  if (config_.depth_by_consensus) depth_vote_.reset(solid_.origin, solid_.cell, solid_.nx, solid_.ny, solid_.nz);
  carve_silhouette(r, r.camera, r.mask, spacing);
  for (const auto& v : r.silhouettes) carve_silhouette(r, v.camera, v.mask, spacing);
  if (config_.depth_by_consensus) {
    for (std::size_t i = 0; i < solid_.value.size(); ++i) {
      if (solid_.value[i] != 0 && depth_vote_.value[i] == kTooDeep) {
        solid_.value[i] = 0;
        ++stats_.depth_carved;
      }
    }
  }
  for (std::size_t i = 0; i < solid_.value.size(); ++i) solid_.value[i] = (solid_.value[i] | observed_.value[i]) != 0 ? 1 : 0;
  stats_.ms_silhouettes = lap();
  remove_floaters();
  fill_cavities();
  fill_diagonal_squares(solid_);
  stats_.solid_cells = std::size_t(std::count(solid_.value.begin(), solid_.value.end(), std::uint8_t(1)));

  // Space carving: surface a sensor saw through is not there. Carve the unobserved cells at
  // such vertices and mesh again, a few rounds, so the planner is not sent to scan it either.
  std::vector<std::uint8_t> contradicted;
  stats_.ms_cleanup = lap();
  for (int round = 0;; ++round) {
    mesh_solid(solid_, mesh_, {}, &mesher_);
    if (mesh_.triangles.empty()) return Status::error("geometric predictor: the carved solid is empty");
    mark_seen_but_empty(r, mesh_, spacing, contradicted);
    if (round == config_.carving_rounds) break;
    std::size_t carved = 0;
    for (std::size_t v = 0; v < mesh_.vertices.size(); ++v) {
      if (contradicted[v] == 0) continue;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3f offset((corner & 1) ? 0.5F : -0.5F, (corner & 2) ? 0.5F : -0.5F, (corner & 4) ? 0.5F : -0.5F);
        const Eigen::Vector3i c = solid_.cell_of(mesh_.vertices[v] + cell * offset);
        if (solid_.inside(c.x(), c.y(), c.z()) && solid_.at(c.x(), c.y(), c.z()) != 0 && observed_.at(c.x(), c.y(), c.z()) == 0) {
          solid_.at(c.x(), c.y(), c.z()) = 0;
          ++carved;
        }
      }
    }
    stats_.visibility_carved += carved;
    if (carved == 0) break;
    remove_floaters();
    fill_diagonal_squares(solid_);
  }
  stats_.ms_mesh_and_visibility = lap();
  const PointBuckets snap_points(r.points, snap_radius(cell, spacing));
  snap_mesh_to_observed(r, snap_points, mesh_, cell);
  densify(r, mesh_, contradicted, out);
  // The samples too: one between snapped vertices lies on their chord, off a curved or
  // faceted patch by up to a cell, which is more than the scores' tolerance.
  snap_to_observed(r, snap_points, std::span<Eigen::Vector3f>(out.points).subspan(r.points.size()), cell);
  stats_.ms_densify = lap();
  // The planner's mesh: the solid closed over openings no viewpoint fits through (a cube of
  // 2 * reach + 1 cells about as wide as the opening), then coarser copies until it fits the
  // triangle budget.
  const double opening_cells = config_.planning_min_opening / (double(cell) * r.normalisation.scale);
  const int reach = std::isfinite(opening_cells) && opening_cells > 1 ? int(std::lround((opening_cells - 1.0) / 2.0)) : 0;
  if (reach > 0) {
    const bool memory = config_.closure_hold > 0;
    if (memory) before_closure_ = solid_.value;
    stats_.opening_filled = close_narrow_openings(solid_, reach, reached_, near_, stack_);
    if (memory) {
      // Openings closed in the last few predictions stay closed (closure_memory.hpp); only what
      // this closure filled is remembered, or a held cell would hold itself for ever.
      std::vector<std::uint8_t>& closed = before_closure_;
      for (std::size_t i = 0; i < solid_.value.size(); ++i) closed[i] = solid_.value[i] != 0 && closed[i] == 0;
      stats_.opening_held = closure_memory_.apply(solid_, r.normalisation);
      closure_memory_.remember(solid_, closed, r.normalisation);
    }
    if (stats_.opening_filled + stats_.opening_held > 0) {
      fill_diagonal_squares(solid_);
      mesh_solid(solid_, mesh_, {}, &mesher_);
      snap_mesh_to_observed(r, snap_points, mesh_, cell);
    }
  }
  VoxelGrid coarse;
  for (int factor = 2; mesh_.triangles.size() > config_.max_mesh_triangles && factor <= 6; ++factor) {
    pool(solid_, factor, coarse);
    fill_diagonal_squares(coarse);
    mesh_solid(coarse, mesh_, {}, &mesher_);
    snap_mesh_to_observed(r, PointBuckets(r.points, snap_radius(coarse.cell, spacing)), mesh_, coarse.cell);
    stats_.mesh_pooling = factor;
  }
  out.vertices = mesh_.vertices;
  out.triangles = mesh_.triangles;
  return Status::ok();
}

}  // namespace flyco::prediction
