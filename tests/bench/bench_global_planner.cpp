// SPDX-License-Identifier: Apache-2.0
// The global planner's figures (issue "Consistency-aware global coverage planning"):
//  1. the configuration-space comparison: the paper's inliers (Eqs. 8-9) against an exact SDF
//     query and plain ray casting to the centroid, on the same candidate viewpoints of each
//     closed mesh, timed and scored against the generalised winding number;
//  2. FC-Planner's public scenes under its published settings, side by side with its figures;
//  3. full cycles on the 18 m office building, stage by stage, on one core and with a worker;
//  4. consistency on and off: the office planned, its mesh refined by up to 4 cm, planned again;
//  5. the reachable space's flood fill over the closed loop's obstacle grid (134 x 134 x 50
//     cells of 0.3 m), against section 3's full cycle;
//  6. the camera record's recheck of a new prediction's unmarked targets against kept views
//     (flyco-sim --recheck-views), on the fire station, against section 3's full cycle, and
//     the choice of the targets near mapped points that --recheck-support limits it to, from
//     every mapped voxel and from one a 0.25 m cell (--support-cell).
// Timings are medians over repetitions on one core (no worker threads).
//
//   ./build/host-release/tests/bench/bench_global_planner [repetitions, default 7]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "flyco/planning/camera_coverage_record.hpp"
#include "flyco/planning/global_planner.hpp"
#include "flyco/planning/cell_thinner.hpp"
#include "flyco/planning/point_kd_tree.hpp"
#include "flyco/planning/reachable_space.hpp"
#include "flyco/platform/clock.hpp"
#include "box_clearance_grid.hpp"
#include "pinhole_view.hpp"
#include "planner_scene.hpp"
#include "route_consistency.hpp"

namespace {

using namespace flyco;
const std::string kSource = FLYCO_SOURCE_DIR;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double ms_since(platform::Nanos t0) { return double((platform::cpu_stopwatch_now() - t0).count()) * 1e-6; }

planning::SurfaceMesh load(const std::string& name, bool on_ground) {
  planning::SurfaceMesh m;
  const auto status = test::load_surface(kSource + "/tests/data/closed/" + name + ".obj", m);
  if (!status.is_ok()) {
    std::fprintf(stderr, "%s\n", status.message().c_str());
    std::exit(1);
  }
  if (on_ground) {  // the point-cloud scenes float; stand them on z = 0 like a building
    float low = m.vertices.front().z();
    for (const auto& v : m.vertices) low = std::min(low, v.z());
    for (auto& v : m.vertices) v.z() -= low;
  }
  return m;
}

void configuration_space(const std::string& name, const planning::SurfaceMesh& mesh, int reps) {
  const auto normals = planning::vertex_normals(mesh);
  planning::TriangleBvh bvh;
  bvh.build(mesh);
  // The candidates a cycle tests: two per seed target, 5 m out along +- the normal.
  const auto targets = planning::sample_surface(mesh, 1.5F);
  std::vector<Eigen::Vector3f> candidates;
  for (std::size_t i = 0; i < targets.points.size(); ++i)
    for (float side : {1.0F, -1.0F}) candidates.push_back(targets.points[i] + side * 5.0F * targets.normals[i]);
  std::vector<std::uint8_t> truth(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) truth[i] = planning::winding_number(mesh, candidates[i]) > 0.5 ? 1 : 0;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& v : mesh.vertices) centroid += v;
  centroid /= float(mesh.vertices.size());

  std::vector<double> inlier_build, inlier_query, sdf_build, sdf_query, ray_query;
  std::size_t inlier_wrong = 0, sdf_wrong = 0, ray_wrong = 0, inlier_unsafe = 0, sdf_unsafe = 0, ray_unsafe = 0;
  std::size_t inliers = 0;
  for (int r = 0; r < reps; ++r) {
    auto t = platform::cpu_stopwatch_now();
    planning::InlierSet set;
    (void)set.build(mesh, normals, bvh);
    inlier_build.push_back(ms_since(t));
    inliers = set.points().size();
    t = platform::cpu_stopwatch_now();
    std::vector<std::uint8_t> a(candidates.size());
    for (std::size_t i = 0; i < candidates.size(); ++i) a[i] = set.inside(candidates[i], bvh) ? 1 : 0;
    inlier_query.push_back(ms_since(t));
    t = platform::cpu_stopwatch_now();
    planning::SignedDistance sdf;
    sdf.build(mesh, bvh);
    sdf_build.push_back(ms_since(t));
    t = platform::cpu_stopwatch_now();
    std::vector<std::uint8_t> b(candidates.size());
    for (std::size_t i = 0; i < candidates.size(); ++i) b[i] = sdf.inside(candidates[i]) ? 1 : 0;
    sdf_query.push_back(ms_since(t));
    t = platform::cpu_stopwatch_now();
    std::vector<std::uint8_t> c(candidates.size());
    for (std::size_t i = 0; i < candidates.size(); ++i) c[i] = planning::inside_by_centroid_ray(candidates[i], centroid, bvh) ? 1 : 0;
    ray_query.push_back(ms_since(t));
    if (r == 0) {
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        inlier_wrong += a[i] != truth[i] ? 1 : 0;
        sdf_wrong += b[i] != truth[i] ? 1 : 0;
        ray_wrong += c[i] != truth[i] ? 1 : 0;
        // Unsafe: inside, but called outside (a viewpoint in the structure).
        inlier_unsafe += (truth[i] != 0 && a[i] == 0) ? 1 : 0;
        sdf_unsafe += (truth[i] != 0 && b[i] == 0) ? 1 : 0;
        ray_unsafe += (truth[i] != 0 && c[i] == 0) ? 1 : 0;
      }
    }
  }
  const double n = double(candidates.size());
  auto row = [&](const char* method, double build, double query, std::size_t wrong, std::size_t unsafe) {
    std::printf("  %-14s %-22s %9.2f %9.2f %9.2f %9.2f%% %7zu\n", name.c_str(), method, build, query, build + query,
                100.0 * (1.0 - double(wrong) / n), unsafe);
  };
  std::printf("  %s: %zu triangles, %zu candidates (%zu inside by winding number), %zu inliers\n", name.c_str(),
              mesh.triangles.size(), candidates.size(), std::size_t(std::count(truth.begin(), truth.end(), 1)), inliers);
  row("inliers (paper)", median(inlier_build), median(inlier_query), inlier_wrong, inlier_unsafe);
  row("SDF (pseudonormal)", median(sdf_build), median(sdf_query), sdf_wrong, sdf_unsafe);
  row("ray to centroid", 0.0, median(ray_query), ray_wrong, ray_unsafe);
}

struct SceneResult {
  std::size_t viewpoints = 0;
  double length = 0, total_ms = 0, coverage = 0;
  planning::CycleStats stats;
};

SceneResult plan_scene(const planning::SurfaceMesh& mesh, const planning::GlobalPlannerConfig& config, int reps) {
  SceneResult out;
  std::vector<double> totals;
  planning::GlobalPlan plan;
  for (int r = 0; r < reps; ++r) {
    planning::GlobalPlanner planner(config);  // fresh: a first cycle every time
    planning::PlannerInput input;
    input.mesh = &mesh;
    Eigen::Vector3f lo = mesh.vertices.front(), hi = lo;
    for (const auto& v : mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    input.drone.position = {0.5F * (lo.x() + hi.x()), lo.y() - 10.0F, 2.0F};
    const auto status = planner.plan(input, plan);
    if (!status.is_ok()) {
      std::fprintf(stderr, "plan: %s\n", status.message().c_str());
      std::exit(1);
    }
    totals.push_back(plan.stats.total_ms);
  }
  out.viewpoints = plan.viewpoints.size();
  out.length = plan.route.length;
  out.total_ms = median(totals);
  out.stats = plan.stats;
  test::CoverageScene scene;
  (void)test::make_coverage_scene(test::to_world_mesh(mesh), mesh, 0.3F, config.camera, 0.1, scene);
  std::vector<planning::Viewpoint> flown;
  for (const auto& w : plan.route.path)
    if (w.viewpoint >= 0) flown.push_back(w.pose);
  out.coverage = test::fly_viewpoints(scene, flown, config.camera);
  return out;
}

planning::GlobalPlannerConfig fc_planner_settings(float range) {
  planning::GlobalPlannerConfig c;
  c.camera.hfov = 75.0F * float(M_PI) / 180.0F;
  c.camera.vfov = 55.0F * float(M_PI) / 180.0F;
  c.camera.max_range = range;
  c.viewpoints.viewing_distance = 0.625F * range;  // 5 m of 8, as for the office
  c.route.max_speed = 2.0F;
  return c;
}

// The closed loop's obstacle grid round a drone 8 m west of a 20 x 12 x 8 m hall of 0.3 m
// walls with a 1 m window, on mapped ground: the clearance is the distance to the nearest box.
flyco::topics::ClearanceGrid hall_grid() {
  const float t = 0.3F;
  const std::vector<flyco::test::ObstacleBox> boxes = {
      {{-30, -30, -0.3F}, {30, 30, 0}}, {{0, 0, 0}, {20, t, 8}},    {{0, 12 - t, 0}, {20, 12, 8}},
      {{20 - t, 0, 0}, {20, 12, 8}},    {{0, 0, 8 - t}, {20, 12, 8}}, {{0, 0, 0}, {t, 5.5F, 8}},
      {{0, 6.5F, 0}, {t, 12, 8}},       {{0, 5.5F, 0}, {t, 6.5F, 3}}, {{0, 5.5F, 4}, {t, 6.5F, 8}}};
  flyco::topics::ClearanceGrid grid({0.3F, {134, 134, 50}});
  // No scan has seen the hall's inside; the grid's east face (x = 12.2) cuts it.
  flyco::test::fill_from_boxes(grid, Eigen::Vector3f(-8, 6, 3), boxes, [t](const Eigen::Vector3f& p) {
    return !(p.x() > t && p.x() < 20 - t && p.y() > t && p.y() < 12 - t && p.z() < 8 - t);
  });
  return grid;
}

// Section 6: `views` camera frames on a spiral 5 m off the fire station's walls (x +-10.8 m,
// y +-6 m, 0-12 m), each looking at the wall point level with it.
// `targets`: the fire station's at the planner's spacing.
void recheck_cost(const planning::SurfaceMesh& fire, const planning::CoverageTargets& targets, int views, int reps, double cycle_ms) {
  planning::TriangleBvh bvh;
  bvh.build(fire);
  const float spacing = planning::GlobalPlannerConfig{}.effective_target_spacing();
  std::vector<planning::PinholeView> frames;
  for (int k = 0; k < views; ++k) {
    const double a = 2 * M_PI * 3 * k / views;  // three turns, rising from 2 m to 12 m
    const Eigen::Vector3d wall(10.8 * std::cos(a), 6.0 * std::sin(a), 2.0 + 10.0 * k / views);
    const Eigen::Vector3d out(std::cos(a) / 10.8, std::sin(a) / 6.0, 0);
    frames.push_back(flyco::test::pinhole_towards(wall + 5.0 * out.normalized(), wall));
  }
  // The next prediction: the west face 0.8 m further out, as the fire station's upper west wall
  // came in seed 3 (issue 8's note, session 37).
  planning::SurfaceMesh moved = fire;
  for (auto& v : moved.vertices)
    if (v.x() < -9.0F) v.x() -= 0.8F;
  planning::TriangleBvh moved_bvh;
  moved_bvh.build(moved);
  const planning::CoverageTargets moved_targets = planning::sample_surface(moved, spacing);
  planning::CameraCoverageConfig config;
  config.view_log = std::size_t(views);
  std::vector<double> cold_ms, moved_ms;
  std::size_t cold_gain = 0, moved_gain = 0;
  double share_before = 0, share_after = 0;
  for (int r = 0; r < std::max(reps, 5); ++r) {
    // Cold: every view kept, none marked (the most a recheck can have to do).
    planning::CameraCoverageRecord cold(config);
    for (const auto& f : frames) cold.log_view(f);
    platform::Nanos t0 = platform::cpu_stopwatch_now();
    cold_gain = cold.recheck(targets, bvh);
    cold_ms.push_back(ms_since(t0));
    // The mission's case: the views marked the mesh they came with; the next one moved a face.
    planning::CameraCoverageRecord record(config);
    for (const auto& f : frames) record.add_view(f, targets, bvh);
    share_before = record.covered_share(moved_targets);
    t0 = platform::cpu_stopwatch_now();
    moved_gain = record.recheck(moved_targets, moved_bvh);
    moved_ms.push_back(ms_since(t0));
    share_after = record.covered_share(moved_targets);
  }
  std::printf("  %zu targets, %d kept views; cold (nothing marked): %.2f ms median of %zu, %zu targets gained\n", targets.points.size(),
              views, median(cold_ms), cold_ms.size(), cold_gain);
  std::printf("  west face moved 0.8 m: %.2f ms (%.1f%% of section 3's cycle, %.1f ms), %zu targets gained, "
              "seen by two views %.1f%% -> %.1f%%\n",
              median(moved_ms), 100 * median(moved_ms) / cycle_ms, cycle_ms, moved_gain, 100 * share_before, 100 * share_after);
}

// Section 6, with --recheck-support: which of the new prediction's targets lie within 1 m of a
// mapped target point (the scan loop's PointKdTree over the target voxels, built once per
// prediction), from every voxel and from one a 0.25 m cell (--support-cell 0.25, CellThinner).
// The mapped points: the fire station's surface at the map's 0.1 m voxels, about what its
// target map holds at the end of a scan (165,000 voxels in the trial's seed 3).
void recheck_support_cost(const planning::SurfaceMesh& fire, const planning::CoverageTargets& targets, int reps, double cycle_ms) {
  const std::vector<Eigen::Vector3f> mapped = planning::sample_surface(fire, 0.1F).points;
  std::vector<std::uint8_t> every_voxel;  // the mask from all points, that thinning is compared with
  for (const float cell : {0.0F, 0.25F}) {
    std::vector<double> thin_ms, build_ms, mask_ms;
    std::vector<std::uint8_t> eligible;
    std::vector<Eigen::Vector3f> support;
    planning::CellThinner thinner(cell);
    for (int r = 0; r < std::max(reps, 5); ++r) {
      planning::PointKdTree tree;
      platform::Nanos t0 = platform::cpu_stopwatch_now();
      thinner.thin(mapped, support);
      thin_ms.push_back(ms_since(t0));
      t0 = platform::cpu_stopwatch_now();
      tree.build(support);
      build_ms.push_back(ms_since(t0));
      t0 = platform::cpu_stopwatch_now();
      tree.near_mask(targets.points, 1.0F, eligible);
      mask_ms.push_back(ms_since(t0));
    }
    if (cell <= 0) every_voxel = eligible;
    std::size_t near = 0, changed = 0;
    for (std::size_t i = 0; i < eligible.size(); ++i) {
      near += eligible[i];
      changed += eligible[i] != every_voxel[i];
    }
    const double total = (cell > 0 ? median(thin_ms) : 0.0) + median(build_ms) + median(mask_ms);
    std::printf("  support within 1 m, %s: %zu points, thin %.2f ms + tree %.2f ms + %zu targets %.2f ms = %.1f%% of section 3's "
                "cycle; %zu near, %zu changed\n",
                cell > 0 ? "one per 0.25 m cell" : "every voxel", support.size(), cell > 0 ? median(thin_ms) : 0.0, median(build_ms),
                targets.points.size(), median(mask_ms), 100 * total / cycle_ms, near, changed);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  std::printf("1. Configuration space: inside tests on each cycle's candidates (ms, median of %d)\n", reps);
  std::printf("  %-14s %-22s %9s %9s %9s %10s %7s\n", "mesh", "method", "build", "queries", "total", "correct", "unsafe");
  const planning::SurfaceMesh office = load("office_building", false);
  const planning::SurfaceMesh fire = load("fire_station", false);
  const planning::SurfaceMesh christ = load("christ", true);
  const planning::SurfaceMesh pipe = load("pipe", true);
  configuration_space("office", office, reps);
  configuration_space("fire_station", fire, reps);
  configuration_space("christ", christ, reps);
  configuration_space("pipe", pipe, reps);

  std::printf("\n2. FC-Planner scenes (75 x 55 deg camera, 2 m/s; FC-Planner's published figures beside ours)\n");
  std::printf("  %-8s %-12s %10s %11s %11s %10s\n", "scene", "planner", "compute ms", "viewpoints", "path m", "coverage");
  const SceneResult c = plan_scene(christ, fc_planner_settings(8.0F), reps);
  std::printf("  %-8s %-12s %10.1f %11d %11.1f %9.1f%%\n", "christ", "FC-Planner", 506.7, 111, 530.4, 99.7);
  std::printf("  %-8s %-12s %10.1f %11zu %11.1f %9.1f%%\n", "christ", "ours", c.total_ms, c.viewpoints, c.length, 100 * c.coverage);
  const SceneResult p = plan_scene(pipe, fc_planner_settings(11.0F), reps);
  std::printf("  %-8s %-12s %10.1f %11d %11.1f %9.1f%%\n", "pipe", "FC-Planner", 1614.8, 210, 1440.4, 97.5);
  std::printf("  %-8s %-12s %10.1f %11zu %11.1f %9.1f%%\n", "pipe", "ours", p.total_ms, p.viewpoints, p.length, 100 * p.coverage);

  std::printf("\n3. Full cycle on the office building (18.9 m tall), ms, median of %d\n", reps);
  const SceneResult o = plan_scene(office, planning::GlobalPlannerConfig{}, reps);
  std::printf("  total %.1f (last run: prepare %.1f, inliers %.1f, viewpoints %.1f, grouping %.1f, route %.1f); "
              "%zu viewpoints, %.1f m, coverage %.2f%%\n",
              o.total_ms, o.stats.prepare_ms, o.stats.inliers_ms, o.stats.viewpoints_ms, o.stats.grouping_ms,
              o.stats.route_ms, o.viewpoints, o.length, 100 * o.coverage);
  {
    planning::GlobalPlannerConfig two;
    two.workers = 1;
    const SceneResult w = plan_scene(office, two, reps);
    std::printf("  with one worker thread besides the caller (2 cores): total %.1f, route %.1f\n", w.total_ms, w.stats.route_ms);
  }

  std::printf("\n4. Consistency (office, second cycle after a 4 cm refinement of the mesh)\n");
  std::printf("  %-5s %8s %10s %12s %14s %10s %10s\n", "mode", "reused", "viewpoints", "kept", "first 2 kept", "path m", "cycle ms");
  for (const bool on : {true, false}) {
    planning::GlobalPlannerConfig config;
    config.consistency = on;
    planning::GlobalPlanner planner(config);
    planning::PlannerInput input;
    input.drone.position = {0, -20, 2};
    planning::GlobalPlan first, second;
    input.mesh = &office;
    (void)planner.plan(input, first);
    const planning::SurfaceMesh refined = planning::test::nudged(office, 1);
    input.mesh = &refined;
    (void)planner.plan(input, second);
    std::printf("  %-5s %8zu %10zu %11.0f%% %13.0f%% %10.1f %10.1f\n", on ? "on" : "off", second.stats.reused,
                second.viewpoints.size(), 100 * planning::test::kept_share(first, second),
                100 * planning::test::first_groups_kept(first, second, 2), second.route.length, second.stats.total_ms);
  }

  std::printf("\n5. Reachable space: one flood fill of the closed loop's obstacle grid (134 x 134 x 50 cells of 0.3 m)\n");
  {
    const topics::ClearanceGrid grid = hall_grid();
    planning::ReachableSpaceOptions options;
    options.safe_radius = 1.0F;  // flyco-sim's A* safe radius
    planning::ReachableSpace space(options);
    std::vector<double> fill_ms;
    for (int r = 0; r < std::max(reps, 5); ++r) {
      const platform::Nanos t0 = platform::cpu_stopwatch_now();
      space.fill(grid, Eigen::Vector3f(-8, 6, 3));
      fill_ms.push_back(ms_since(t0));
    }
    const double fill = median(fill_ms);
    std::printf("  fill %.2f ms median of %zu (%.1f%% of section 3's cycle, %.1f ms); %zu of %d cells reached, "
                "the hall's inside %s\n",
                fill, fill_ms.size(), 100 * fill / o.total_ms, o.total_ms, space.reached_cells(), grid.size().prod(),
                space.reachable(Eigen::Vector3f(10, 6, 3)) ? "reached (wrong)" : "not reached");
  }

  std::printf("\n6. Camera record recheck (--recheck-views): a new prediction's unmarked targets against the kept views\n");
  const planning::CoverageTargets fire_targets = planning::sample_surface(fire, planning::GlobalPlannerConfig{}.effective_target_spacing());
  for (const int views : {300, 1200}) recheck_cost(fire, fire_targets, views, reps, o.total_ms);
  recheck_support_cost(fire, fire_targets, reps, o.total_ms);
  return 0;
}
