// SPDX-License-Identifier: Apache-2.0
// flyco-sim: the onboard stack against a simulated scene in lockstep. By default the scan
// mission (scan_mission.hpp): prompt, take-off, the closed perception -> prediction ->
// planning loop, return, landing, delivery and report. With --hover, a systems-check flight
// (check_flight.hpp) instead. Both write the first camera frame with the prompt drawn.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "check_flight.hpp"
#include "flyco/hal/sim/coverage_evaluator.hpp"
#include "flyco/hal/sim/scene.hpp"
#include "flyco/mapping/mission_octree.hpp"
#include "lockstep_stack.hpp"
#include "scan_mission.hpp"
#include "scene_setup.hpp"

namespace {

using namespace flyco;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct Options {
  std::string scene = FLYCO_DEFAULT_SCENE;
  double hover_seconds = 0;  // > 0: the systems-check flight instead of the mission
  std::string out = "flyco-sim-out";
  sim_app::ScanMissionOptions mission;
};

const char* kUsage =
    "usage: flyco-sim [--scene FILE] [--out DIR] [--max-time S] [--max-scan S] [--onboard-only] [--link-outage FROM:TO]... [--seed N] [--box X0,Y0,X1,Y1]\n"
    "                 [--true-mesh FILE | --no-consistency | --free-viewpoints | --synchronous | --blind-floor | --two-stage | --explore z1|z2] [--hover S]\n"
    "                 [--lidar-mount upright|inverted] [--new-surface-hold N[:M]]\n"
    "                 [--observed-reach N] [--planner-views N] [--own-cell-marks] [--no-map-free-space] [--depth-consensus] [--rise-persistence N] [--matched-groups N] [--match-radius M] [--normal-radius M]\n"
    "                 [--min-opening M] [--min-new-targets N] [--no-reachable-viewpoints] [--no-recheck-views] [--mark-support M | --recheck-support M]\n"
    "                 [--no-imaged-guess-observed] [--support-cell M] [--completion-reach] [--no-delivered-views] [--record-requests DIR] [--record-route-targets] [--record-coverage]\n"
    "                 [--coverage-threshold F] [--completion-window S]\n"
    "  --scene FILE          scene file (default: the bundled fire-station scene)\n"
    "  --out DIR             delivery folder (default ./flyco-sim-out)\n"
    "  --max-time S          simulated seconds before the run is cut (default 1500)\n"
    "  --max-scan S          scanning time after which the mission returns (default 900)\n"
    "  --onboard-only        no ground station: the onboard predictor from the start\n"
    "  --link-outage FROM:TO the ground link is down from FROM to TO s of simulated time\n"
    "  --seed N              benchmark seed: moves the take-off point, the user's box, sensor noise and model failures (0: as written)\n"
    "  --box X0,Y0,X1,Y1     the user's box on the first camera frame (px) instead of the scene's\n"
    "  --true-mesh FILE      upper bound: the target's true closed mesh is the prediction (e.g. tests/data/closed/)\n"
    "  --no-consistency      ablation: the global planner's consistency steps off\n"
    "  --free-viewpoints     ablation: the local planner may move the viewpoints like free waypoints\n"
    "  --synchronous         ablation: global planning runs serially on the local planner's thread\n"
    "  --blind-floor         safety variant: over the predicted structure, unseen space below the LiDAR's lower edge is an obstacle\n"
    "  --lidar-mount M       the Mid-360 upright on top (blind below -7 degrees) or inverted under the body (blind above +7); default: the scene's\n"
    "  --new-surface-hold N[:M] surface is planned for once N successive predictions have it within M m (default 1: every prediction whole; M default 1)\n"
    "  --observed-reach N      the planner counts a target observed with a camera mark within N cells (0.35 m) of it (default 1)\n"
    "  --planner-views N       the planner plans for a target until N views saw it (default 1; completion counts 2)\n"
    "  --own-cell-marks      variant: a camera mark counts only for the targets in its own 0.35 m cell (planner and completion)\n"
    "  --no-map-free-space   prediction requests do not carry the space around the target the map has seen empty (default: they do)\n"
    "  --depth-consensus     variant: the predictors carve hidden depth only where no view keeps it\n"
    "  --rise-persistence N  the prior rises above the observed top only as far as the masks of N successive requests all show (default 3)\n"
    "  --min-opening M       the planner's mesh is closed over openings narrower than M m, so no route goes in through them (default 2)\n"
    "  --matched-groups N    groups of the last route's sequence held first, matched to this cycle's (Eq. 12's m; default 2)\n"
    "  --match-radius M      a last route's group is matched only to one within M m chamfer distance (default 2)\n"
    "  --normal-radius M     variant: the planner judges each target by its normal averaged over the targets within M m (default 0: facet normals)\n"
    "  --min-new-targets N   a viewpoint is kept only if it sees at least N open targets (default 10)\n"
    "  --no-reachable-viewpoints viewpoints also where no way leads from the drone (a room behind a window)\n"
    "  --no-recheck-views    a new prediction's targets no camera mark credits are not checked against the views so far\n"
    "  --mark-support M      camera views count (and recheck) only for targets within M m of a mapped target point (default 1; 0: all)\n"
    "  --recheck-support M   variant: every view counts; only the recheck is limited to targets within M m of a mapped point\n"
    "  --no-imaged-guess-observed the planner plans again for what views imaged where no target point is mapped yet\n"
    "  --support-cell M      the support is one mapped point per M m cell (default 0.25; 0: every target voxel)\n"
    "  --completion-reach    variant: completion leaves out the surface no viewpoint could see (a floor's underside a hand's width up)\n"
    "  --no-delivered-views  every segmented frame is a view for the camera record, not only the frames the image recorder keeps\n"
    "  --coverage-threshold F share of the predicted surface seen at which scanning may end, with the prediction settled (default 0.97)\n"
    "  --completion-window S completion takes the best coverage of the predictions of the last S s, and that many settled among them\n"
    "                        (default 10; 0: the newest prediction, and that many settled in a row)\n"
    "  --record-requests DIR every prediction request sent to the ground is also written to DIR (for bench_prediction --replay)\n"
    "  --record-route-targets the delivery gets route_targets.csv: per global cycle, each route viewpoint and the surface points it covers\n"
    "  --record-coverage     the delivery gets coverage_targets.csv: the last prediction's targets and the views credited to each\n"
    "  --two-stage           baseline (Plan3D paradigm): lawnmower over the target's area, then one offline coverage plan\n"
    "  --explore z1|z2       baseline (Star-Searcher paradigm): frontier exploration of a box 5 m (z1) or 15 m (z2) around the target\n"
    "  --hover S             fly the systems check (take-off, S s hover with a gimbal sweep, landing)\n";

// A number lo < v < hi (lo <= v with lo_included: an option whose 0 turns its feature off).
bool number(const std::string& option, const std::string& v, double lo, double hi, double& out, const char* unit = "seconds",
            bool lo_included = false) {
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !((lo_included ? out >= lo : out > lo) && out < hi)) {
    std::fprintf(stderr, "flyco-sim: %s: expected %s in %c%g, %g), got '%s'\n", option.c_str(), unit, lo_included ? '[' : '(', lo, hi,
                 v.c_str());
    return false;
  }
  return true;
}

// A whole number of `what` in [lo, hi] for `option`; false, with the message, otherwise.
bool whole_number(const std::string& option, const std::string& v, int lo, int hi, const char* what, int& out) {
  char tail = 0;
  if (std::sscanf(v.c_str(), "%d%c", &out, &tail) != 1 || out < lo || out > hi) {
    std::fprintf(stderr, "flyco-sim: %s: expected a whole number of %s from %d to %d, got '%s'\n", option.c_str(), what, lo, hi, v.c_str());
    return false;
  }
  return true;
}

// A length in metres, lo < v < hi (lo <= v with lo_included), for an option that is unset until given.
bool metres(const std::string& option, const std::string& v, double lo, double hi, std::optional<double>& out, bool lo_included = false) {
  double m = 0;
  if (!number(option, v, lo, hi, m, "metres", lo_included)) return false;
  out = m;
  return true;
}

// The options followed by a value (each is read in parse's value branch).
bool takes_value(const std::string& option) {
  static constexpr std::array<const char*, 26> kValued = {
      "--scene",          "--hover",          "--out",          "--max-time",         "--max-scan",
      "--link-outage",    "--seed",           "--true-mesh",    "--box",              "--explore",
      "--lidar-mount",    "--new-surface-hold", "--observed-reach", "--record-requests", "--rise-persistence",
      "--matched-groups", "--match-radius",   "--min-opening",  "--min-new-targets",  "--coverage-threshold",
      "--completion-window", "--recheck-support", "--mark-support", "--support-cell", "--normal-radius",
      "--planner-views"};
  for (const char* v : kValued)
    if (option == v) return true;
  return false;
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--onboard-only") {
      o.mission.onboard_only = true;
    } else if (a == "--no-consistency") {
      o.mission.consistency = false;
    } else if (a == "--free-viewpoints") {
      o.mission.viewpoints_fixed = false;
    } else if (a == "--synchronous") {
      o.mission.synchronous = true;
    } else if (a == "--two-stage") {
      o.mission.two_stage = true;
    } else if (a == "--blind-floor") {
      o.mission.blind_floor = true;
    } else if (a == "--map-free-space") {
      o.mission.map_free_space = true;  // the default since session 42; kept so that older trials' arguments still run
    } else if (a == "--no-map-free-space") {
      o.mission.map_free_space = false;
    } else if (a == "--depth-consensus") {
      o.mission.depth_consensus = true;
    } else if (a == "--no-reachable-viewpoints") {
      o.mission.reachable_viewpoints_only = false;
    } else if (a == "--no-delivered-views") {
      o.mission.delivered_views = false;
    } else if (a == "--no-imaged-guess-observed") {
      o.mission.imaged_guess_observed = false;
    } else if (a == "--no-recheck-views") {
      o.mission.recheck_views = false;
    } else if (a == "--own-cell-marks") {
      o.mission.own_cell_marks = true;
    } else if (a == "--completion-reach") {
      o.mission.completion_within_reach = true;
    } else if (a == "--record-route-targets") {
      o.mission.record_route_targets = true;
    } else if (a == "--record-coverage") {
      o.mission.record_coverage = true;
    } else if (takes_value(a) && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--scene") o.scene = v;
      if (a == "--out") o.out = v;
      if (a == "--true-mesh") o.mission.true_mesh = v;
      if (a == "--record-requests") o.mission.record_requests = v;
      if (a == "--explore") {
        if (v != "z1" && v != "z2") {
          std::fprintf(stderr, "flyco-sim: --explore: expected z1 (the tight box) or z2 (the loose one), got '%s'\n", v.c_str());
          return false;
        }
        o.mission.explore_box = v == "z1" ? 1 : 2;
      }
      if (a == "--lidar-mount") {
        hal::LidarMount mount{};
        if (!hal::lidar_mount_from_name(v, mount)) {
          std::fprintf(stderr, "flyco-sim: --lidar-mount: expected upright or inverted, got '%s'\n", v.c_str());
          return false;
        }
        o.mission.lidar_mount = mount;
      }
      if (a == "--box") {
        std::array<int, 4> b{};
        char tail = 0;
        if (std::sscanf(v.c_str(), "%d,%d,%d,%d%c", &b[0], &b[1], &b[2], &b[3], &tail) != 4) {
          std::fprintf(stderr, "flyco-sim: --box: expected X0,Y0,X1,Y1 in pixels, got '%s'\n", v.c_str());
          return false;
        }
        o.mission.box = b;
      }
      if (a == "--hover" && !number(a, v, 0, 3600, o.hover_seconds)) return false;
      if (a == "--max-time" && !number(a, v, 0, 100000, o.mission.max_time_s)) return false;
      if (a == "--new-surface-hold") {
        unsigned n = 0;
        double m = o.mission.new_surface_tolerance_m;
        char tail = 0;
        const bool with_tolerance = v.find(':') != std::string::npos;
        const int got = with_tolerance ? std::sscanf(v.c_str(), "%u:%lf%c", &n, &m, &tail) : std::sscanf(v.c_str(), "%u%c", &n, &tail);
        if (got != (with_tolerance ? 2 : 1) || n < 1 || n > 100 || !(m > 0 && m < 100) || v[0] == '-') {
          std::fprintf(stderr, "flyco-sim: --new-surface-hold: expected N (1 to 100 predictions) or N:M (M metres, above 0), got '%s'\n", v.c_str());
          return false;
        }
        o.mission.new_surface_predictions = n;
        o.mission.new_surface_tolerance_m = m;
      }
      if (a == "--observed-reach" && !whole_number(a, v, 1, 4, "cells", o.mission.observed_reach_cells)) return false;
      if (a == "--planner-views" && !whole_number(a, v, 1, 4, "views", o.mission.planner_views)) return false;
      if (a == "--rise-persistence") {
        int n = 0;
        if (!whole_number(a, v, 1, 8, "requests", n)) return false;
        o.mission.rise_persistence = n;
      }
      if (a == "--matched-groups") {
        int n = 0;
        if (!whole_number(a, v, 0, 8, "groups", n)) return false;
        o.mission.matched_groups = n;
      }
      if (a == "--match-radius" && !metres(a, v, 0.1, 50, o.mission.match_radius_m)) return false;
      if (a == "--normal-radius" && !metres(a, v, 0, 10, o.mission.normal_radius_m, true)) return false;
      if (a == "--min-opening" && !metres(a, v, 0.5, 20, o.mission.min_opening_m)) return false;
      if (a == "--recheck-support" && !metres(a, v, 0, 20, o.mission.recheck_support_m)) return false;
      if (a == "--mark-support" && !metres(a, v, 0, 20, o.mission.mark_support_m, true)) return false;
      if (a == "--support-cell" && !metres(a, v, 0, 5, o.mission.support_cell_m, true)) return false;
      if (a == "--min-new-targets") {
        int n = 0;
        if (!whole_number(a, v, 1, 1000, "targets", n)) return false;
        o.mission.min_new_targets = n;
      }
      if (a == "--max-scan" && !number(a, v, 10, 36000, o.mission.mission.max_scan_s)) return false;
      if (a == "--coverage-threshold" && !number(a, v, 0.05, 1.0001, o.mission.mission.coverage_threshold, "a share")) return false;
      if (a == "--completion-window" && !number(a, v, 0, 120.0001, o.mission.mission.completion_window_s, "seconds", true)) return false;
      if (a == "--seed") {
        char* end = nullptr;
        o.mission.seed = std::strtoull(v.c_str(), &end, 10);
        if (v.empty() || v[0] == '-' || end == v.c_str() || *end != '\0') {
          std::fprintf(stderr, "flyco-sim: --seed: expected a non-negative integer, got '%s'\n", v.c_str());
          return false;
        }
      }
      if (a == "--link-outage") {
        const std::size_t colon = v.find(':');
        double from = 0, to = 0;
        if (colon == std::string::npos || !number(a, v.substr(0, colon), -1, 100000, from) ||
            !number(a, v.substr(colon + 1), from, 100000, to)) {
          std::fprintf(stderr, "flyco-sim: --link-outage: expected FROM:TO seconds with FROM < TO, got '%s'\n", v.c_str());
          return false;
        }
        o.mission.link_outages.emplace_back(from, to);
      }
    } else {
      std::fprintf(stderr, "flyco-sim: unknown or incomplete option '%s'\n%s", a.c_str(), kUsage);
      return false;
    }
  }
  if (o.mission.recheck_support_m && !o.mission.recheck_views) {
    std::fprintf(stderr, "flyco-sim: --recheck-support limits the recheck, which --no-recheck-views turns off\n");
    return false;
  }
  if (o.mission.recheck_support_m && o.mission.mark_support_m) {
    std::fprintf(stderr, "flyco-sim: --mark-support sets the recheck's radius too; give one of it and --recheck-support\n");
    return false;
  }
  if (o.mission.support_cell_m && !o.mission.recheck_support_m && o.mission.mark_support_m == 0.0) {
    std::fprintf(stderr, "flyco-sim: --support-cell thins the support, which --mark-support 0 turns off\n");
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) return 2;
  hal::sim::Scene scene;
  if (auto s = hal::sim::load_scene(opt.scene, scene); !s) {
    std::fprintf(stderr, "flyco-sim: %s\n", s.message().c_str());
    return 2;
  }
  hal::sim::World world;
  std::uint32_t target = 0;
  if (auto s = hal::sim::build_world(scene, world, target); !s) {
    std::fprintf(stderr, "flyco-sim: %s\n", s.message().c_str());
    return 2;
  }
  std::error_code ec;
  fs::create_directories(opt.out, ec);
  if (ec) {
    std::fprintf(stderr, "flyco-sim: cannot create %s: %s\n", opt.out.c_str(), ec.message().c_str());
    return 2;
  }

  if (opt.hover_seconds <= 0) {
    opt.mission.out = opt.out;
    return sim_app::run_scan_mission(scene, world, target, opt.mission);
  }

  sim_app::LockstepStack stack(world, sim_app::simulator_config(scene));
  // Mapping and perception in the loop: the map and the target map the flight builds, exported
  // as OctoMap files. The mission octree follows the window (absorbed before every move).
  stack.enable_mapping({});
  stack.enable_perception(sim_app::segmenter_config(scene, world), {}, sim_app::perception_prompt(sim_app::mission_prompt(scene.prompt)));
  mapping::MissionOctree octree(stack.mapping()->map().resolution());
  stack.set_before_recenter([&](mapping::OccupancyMap& map) { octree.absorb(map); });
  sim_app::CheckFlight flight(stack.fc(), stack.gimbal(), std::chrono::duration_cast<platform::Nanos>(
                                                              std::chrono::duration<double>(opt.hover_seconds)));
  hal::sim::CoverageEvaluator coverage(world, target);

  std::printf("flyco-sim: scene '%s' (%zu objects), prompt \"%s\"\n", scene.name.c_str(), scene.objects.size(),
              scene.prompt.text.c_str());
  std::printf("flyco-sim: systems-check flight (take-off, hover with gimbal sweep, landing), no scanning\n");
  sim_app::write_first_frame(stack, scene, fs::path(opt.out) / "first_frame.png");

  if (auto s = stack.start([&](platform::Nanos now) { flight.step(now); }); !s) {
    std::fprintf(stderr, "flyco-sim: %s\n", s.message().c_str());
    return 1;
  }
  const auto wall_start = std::chrono::steady_clock::now();
  platform::Nanos next_view{0}, next_line{0};
  std::ofstream timeline(fs::path(opt.out) / "coverage.csv");
  timeline << "t_s,state,coverage\n";
  const auto end = stack.run_until(
      [&] {
        const platform::Nanos now = stack.clock().now();
        if (now >= next_view) {  // ground-truth coverage at 2 Hz
          coverage.observe(stack.sim().camera_pose(), stack.sim().camera_intrinsics());
          timeline << double(now.count()) / 1e9 << "," << flight.phase_name() << "," << coverage.completeness() << "\n";
          next_view = now + 500ms;
        }
        if (now >= next_line) {
          const hal::LidarCounters c = stack.lidar().counters();
          std::printf("\r  t=%6.1f s  %-9s  height %5.2f m  coverage %5.1f %%  lidar %7llu packets, %llu lost   ",
                      double(now.count()) / 1e9, flight.phase_name(), stack.sim().vehicle().position.z,
                      100 * coverage.completeness(), static_cast<unsigned long long>(c.packets),
                      static_cast<unsigned long long>(c.lost));
          std::fflush(stdout);
          next_line = now + 1s;
        }
        const auto p = flight.phase();
        return p == sim_app::CheckFlight::Phase::kDone || p == sim_app::CheckFlight::Phase::kFailed ||
               stack.sim().vehicle().collided;
      },
      std::chrono::duration_cast<platform::Nanos>(std::chrono::duration<double>(opt.hover_seconds + 120)));
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  stack.stop();
  std::printf("\n");

  // The mission map as OctoMap files, next to the report.
  const mapping::MappingStage& mapped = *stack.mapping();
  (void)sim_app::write_mission_map(stack, octree, fs::path(opt.out) / "map");
  const perception::RefinerCounters& pc = stack.perception()->refiner().counters();

  const hal::LidarCounters c = stack.lidar().counters();
  const hal::GimbalCounters g = stack.gimbal().counters();
  const auto& v = stack.sim().vehicle();
  const bool ok = flight.phase() == sim_app::CheckFlight::Phase::kDone && !v.collided;
  const double sim_s = double(end.count()) / 1e9;
  std::ofstream report(fs::path(opt.out) / "report.json");
  report << "{\n  \"scene\": \"" << scene.name << "\",\n  \"flight\": \"systems check\",\n"
         << "  \"result\": \"" << (ok ? "landed" : v.collided ? "collision" : "failed") << "\",\n"
         << "  \"failure\": \"" << flight.failure() << "\",\n"
         << "  \"simulated_s\": " << sim_s << ",\n  \"wall_s\": " << wall_s << ",\n"
         << "  \"x_real_time\": " << (wall_s > 0 ? sim_s / wall_s : 0) << ",\n"
         << "  \"target_coverage\": " << coverage.completeness() << ",\n"
         << "  \"target_surface_m2\": " << coverage.surface_area() << ",\n"
         << "  \"battery_left\": " << v.battery << ",\n"
         << "  \"lidar\": {\"packets\": " << c.packets << ", \"points\": " << c.points << ", \"lost\": " << c.lost
         << ", \"crc_errors\": " << c.crc_errors << ", \"malformed\": " << c.malformed << "},\n"
         << "  \"gimbal\": {\"commands\": " << g.commands_sent << ", \"replies\": " << g.replies
         << ", \"errors\": " << g.errors << ", \"timeouts\": " << g.timeouts << "},\n"
         << "  \"mapping\": {\"scans\": " << mapped.counters().scans << ", \"points\": " << mapped.counters().points
         << ", \"target_voxels\": " << mapped.targets().voxel_count() << ", \"occupied_leaves\": " << octree.occupied_leaves()
         << "},\n"
         << "  \"perception\": {\"frames\": " << pc.frames << ", \"reinitialisations\": " << pc.reinitialisations
         << ", \"empty_masks\": " << pc.empty_masks << ", \"refused_frames\": " << pc.rejected_frames << "}\n}\n";
  std::printf("flyco-sim: %s after %.1f s simulated in %.1f s (%.1fx real time); target coverage from the "
              "check flight %.1f %%; LiDAR %llu packets, %llu lost\n",
              ok ? "landed" : "FAILED", sim_s, wall_s, wall_s > 0 ? sim_s / wall_s : 0.0, 100 * coverage.completeness(),
              static_cast<unsigned long long>(c.packets), static_cast<unsigned long long>(c.lost));
  std::printf("flyco-sim: mapped %llu scans; target map %zu voxels; perception %llu frames, %llu re-initialisations\n",
              static_cast<unsigned long long>(mapped.counters().scans), mapped.targets().voxel_count(),
              static_cast<unsigned long long>(pc.frames), static_cast<unsigned long long>(pc.reinitialisations));
  std::printf("flyco-sim: wrote %s/{first_frame.png,coverage.csv,report.json,map.bt,map_target.bt}\n", opt.out.c_str());
  if (!flight.failure().empty()) std::fprintf(stderr, "flyco-sim: %s\n", flight.failure().c_str());
  return ok ? 0 : 1;
}
