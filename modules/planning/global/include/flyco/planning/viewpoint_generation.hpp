// SPDX-License-Identifier: Apache-2.0
#pragma once
// Viewpoint generation (paper, "Viewpoint generation", Eq. 10): a dense pool of candidates, two
// per unobserved surface point along plus and minus its normal at the viewing distance; the unsafe
// ones dropped (inside the mesh by the inlier test, too near the mesh or a known obstacle, too
// low); each candidate's visible unobserved surface; then the gravitation-like pruning that
// walks the candidates from the most to the least seeing, pulls each towards its weaker
// neighbours and removes them, until everything that can be seen is covered.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "flyco/planning/camera_model.hpp"
#include "flyco/planning/inside_tests.hpp"
#include "flyco/planning/surface_mesh.hpp"
#include "flyco/planning/triangle_bvh.hpp"

namespace flyco::planning {

// Clearance from the obstacles the map knows that are not the target (trees, other buildings):
// the mapping stage's distance field behind an interface, so the planner core stays free of it.
class ObstacleField {
 public:
  virtual ~ObstacleField() = default;
  // m to the nearest known obstacle, capped at whatever the field stores.
  virtual float clearance(const Eigen::Vector3f& p) const = 0;
  // Whether the drone can get to p from where it is (no wall round it, no window too narrow
  // on the only way in); a field that cannot tell says yes.
  virtual bool reachable(const Eigen::Vector3f& /*p*/) const { return true; }
};

// What the camera has already seen, from the mission's records (the target map's observed
// surface); the planner only plans for the rest.
class ObservedSurface {
 public:
  virtual ~ObservedSurface() = default;
  // The surface at `p` facing `normal` (unit, outward): the far side of a thin wall is not
  // the near side.
  virtual bool observed(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) const = 0;
};

// The surface points the viewpoints must cover: the mesh sampled evenly (each triangle split
// into congruent sub-triangles about `spacing` across, their centroids with the face normal),
// so that coverage does not depend on how finely the predictor happened to triangulate.
struct CoverageTargets {
  std::vector<Eigen::Vector3f> points;   // m, world
  std::vector<Eigen::Vector3f> normals;  // unit, outward
  std::vector<float> areas;              // m^2 each stands for
};
CoverageTargets sample_surface(const SurfaceMesh& mesh, float spacing);

struct ViewpointOptions {
  float viewing_distance = 5.0F;  // m, candidate offset along the vertex normal
  float safe_distance = 1.0F;     // m, from the mesh and from known obstacles (drone radius 0.55 m + margin)
  float min_height = 1.0F;        // m, above the take-off ground (z = 0)
  float merge_radius = 2.5F;      // m, the neighbourhood the gravitation step pulls in (Eq. 10)
  // Candidates come from the targets thinned to one per cell of this size and facing, two each
  // (+/- the normal), so the pool does not grow with the target density. Zero: 0.3 x the
  // viewing distance (1.5 m at 5 m; 1.0 m there costs 2x the time for +0.15% coverage on the
  // office building), which keeps the candidates per camera footprint the same at any range.
  float candidate_spacing = 0.0F;  // m
  float effective_candidate_spacing() const {
    return candidate_spacing > 0 ? candidate_spacing : 0.3F * viewing_distance;
  }
  // A viewpoint, new or carried over, must see at least this many open targets (about 1.5 m^2
  // at the default 0.7 m target spacing). A viewpoint costs the flight to it whatever it sees:
  // on the fire station (seed 1) the route's first viewpoints from 380 to 520 s saw 1-5 targets
  // each (eave undersides, a wall's foot behind clutter), and the camera's share of the
  // building stood at 84 % for 140 s while the drone flew them. 1: any gain keeps a viewpoint.
  std::size_t min_new_targets = 3;
  std::size_t effective_min_new_targets() const { return min_new_targets > 0 ? min_new_targets : 1; }
};

// The mesh and what the planner knows about it for one cycle.
struct CoverageProblem {
  const TriangleBvh* bvh = nullptr;
  const InlierSet* inliers = nullptr;
  const CoverageTargets* targets = nullptr;
  const ObservedSurface* observed = nullptr;  // may be null: nothing seen yet
  const ObstacleField* obstacles = nullptr;   // may be null: no obstacle known
  CameraModel camera;
};

// What became of the viewpoint the drone was flying to (the last route's first) this cycle.
enum class LeadOutcome : std::uint8_t {
  kNoLead,       // no last route, or the caller named none
  kReached,      // the drone is at it: an ordinary last-cycle viewpoint now (Eq. 11)
  kKept,         // carried over, first in `viewpoints`
  kUnsafe,       // too close to the mesh or an obstacle now, or cut off (or the local planner gave it up)
  kNothingLeft,  // fewer than min_new_targets of what it saw are open (it was flown to, or seen on the way)
};
const char* to_string(LeadOutcome outcome);

struct ViewpointSet {
  std::vector<Viewpoint> viewpoints;
  std::vector<std::vector<std::uint32_t>> seen;  // per viewpoint, the unobserved targets it covers
  std::vector<std::uint8_t> reused;              // per viewpoint, 1 when it came from the last cycle
  std::size_t targets = 0;     // unobserved targets
  std::size_t coverable = 0;   // of those, seen by a safe candidate, in patches of at least min_new_targets
  std::size_t covered = 0;     // seen by the chosen viewpoints (equals coverable by construction)
  std::size_t candidates = 0;  // generated
  std::size_t safe_candidates = 0;
  // Candidates and carried-over viewpoints that were safe but for no way to them (Unsafe::kUnreachable).
  std::size_t unreachable = 0;
  LeadOutcome lead = LeadOutcome::kNoLead;  // when kKept, the lead is viewpoints[0]
};

// Why a position is not a safe viewpoint; kSafe when it is.
enum class Unsafe : std::uint8_t { kSafe, kTooLow, kNearMesh, kInsideMesh, kNearObstacle, kUnreachable };

Unsafe check_viewpoint_position(const Eigen::Vector3f& p, const CoverageProblem& problem, const ViewpointOptions& options);

// The targets (indices into `open`, the unobserved ones) a viewpoint sees, written over `out`.
void visible_targets(const Viewpoint& vp, const CoverageProblem& problem, const PointKdTree& open_tree,
                     const std::vector<std::uint32_t>& open, std::vector<std::uint32_t>& out);

// Last cycle's viewpoints and what each saw then (Algorithm 2, FindReusedViewpoints).
struct PreviousViewpoints {
  std::vector<Viewpoint> viewpoints;
  std::vector<std::vector<Eigen::Vector3f>> observations;  // per viewpoint, the surface points it covered
  float sigma = 0;  // m, Eq. 11's threshold: the larger mean edge length of the last and current mesh
  // The viewpoint the drone is flying to (index into `viewpoints`), or -1. It is carried over
  // whenever it is safe and still sees an unobserved target, whatever the chamfer test says,
  // and comes first: not in the paper. Without it a new prediction every second replaced the
  // drone's next viewpoint before it got there in about 3 changes out of 4 (default scene).
  long lead = -1;
};

// CD_u of Eq. 11: the mean distance from each point of `now` to its nearest point of `before`
// (one-directional, so that surface observed in the meantime does not count as change).
float unidirectional_chamfer(const std::vector<Eigen::Vector3f>& now, const std::vector<Eigen::Vector3f>& before);

// A previous viewpoint is reused (kept first; the candidates only cover what the reused ones
// leave) when it is still safe and the surface it sees now lies within sigma of what it saw
// (Eq. 11); the lead, before the others, needs only the first. `previous` may be null.
ViewpointSet generate_viewpoints(const CoverageProblem& problem, const ViewpointOptions& options,
                                 const PreviousViewpoints* previous = nullptr);

}  // namespace flyco::planning
