// SPDX-License-Identifier: Apache-2.0
// Surface prediction on the structures in ../shared/data/structures, scored as in the paper's
// Table "Zero-shot surface prediction" (shape_metrics.hpp), from partial observations made as
// in its data generation (prediction_scene.hpp): per structure, `trials` random subsets of
// 1-8 of 32 views. Baselines in the same run: the observed points alone and their convex hull.
// Also the request's size, encode + decode time, and the ground-side prediction time.
//
//   ./build/host-release/tests/bench/bench_prediction [--trials N] [--only NAME] [--no-mask-rise] [--depth-consensus]
//   ./build/host-release/tests/bench/bench_prediction --replay DIR [--lidar-mount upright|inverted] [--depth-consensus] [--no-mask-rise]
//                                                   [--rise-persistence N] [--closure-hold N] [--depth-per-width W]
//                                                   [--carving-rounds N] [--min-opening M] [--dump DIR]
//                                                   [--truth MESH --truth-at X,Y,Z [--normal-radius M]]
//
// --replay DIR: instead, the requests a flight recorded (flyco-sim --record-requests DIR), in
// order, through one predictor as the ground station answered them, one line of
// GeometricPredictionStats per request (the working grid's cells, how far the masks raised the
// prior and how much further they showed but persistence held back, the cells each step
// carved), then how often the solid changed by more than 10 % from one prediction to the next.
// --lidar-mount: the observers' elevation band (default inverted, the default scene's).
// --no-mask-rise: the prior stops at the observed top (GeometricPredictorConfig::rise_to_masks).
// --depth-consensus: hidden depth carved only where no view keeps it (depth_by_consensus).
// --rise-persistence N: the masks of N successive requests must show the rise (rise_persistence).
// --closure-hold N: openings the planner mesh's closure filled stay filled N predictions (closure_hold).
// --depth-per-width W: hidden depth behind a surface per unit of its seen width (depth_per_width).
// --carving-rounds N: rounds of carving surface an observer saw through (carving_rounds).
// --min-opening M: the planner mesh is closed over openings narrower than M m (planning_min_opening).
// --dump DIR (with --replay): each prediction's planner mesh, in the world frame as the planner
// gets it, to DIR/prediction-<id>.obj (to look at a flip in a mesh viewer or a script).
// --truth MESH --truth-at X,Y,Z (with --replay): each planner mesh against the target's true
// outer surface (tests/data/closed/, placed where the scene puts the target): its area, the
// share within 0.5 m of the truth and how far its normals turn there (planner_mesh_fidelity.hpp),
// then the medians over the flight. --normal-radius: the targets' normals smoothed as the
// global planner's target_normal_radius does.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "convex_hull.hpp"
#include "planner_mesh_fidelity.hpp"
#include "planner_scene.hpp"
#include "flyco/hal/lidar.hpp"
#include "flyco/planning/surface_mesh.hpp"
#include "flyco/prediction/geometric_predictor.hpp"
#include "flyco/prediction/request_builder.hpp"
#include "flyco/prediction/wire_codec.hpp"
#include "prediction_scene.hpp"
#include "shape_metrics.hpp"

using namespace flyco;

namespace {

struct Structure {
  const char* name;
  const char* file;  // under ../shared/data/structures
  const char* text;
};

const Structure kStructures[] = {
    {"apartment", "apartment/apartment.obj", "scan the apartment block"},
    {"fire_station", "fire_station/fire_station.obj", "scan the fire station"},
    {"house_1", "house_1/house_1.obj", "scan the house with the pitched roof"},
    {"office_building", "office_building/office_building.obj", "scan the office building"},
    {"truss_bridge", "truss_bridge/truss_bridge.obj", "scan the steel truss bridge"},
    {"water_tower", "water_tower/water_tower.obj", "scan the water tower"},
    {"wind_turbine", "wind_turbine/wind_turbine.obj", "scan the wind turbine"},
    {"zurich_tower", "zurich_buildings/zurich_bldg_31m_tower.obj", "scan the tower"},
    {"zurich_block", "zurich_buildings/zurich_bldg_30x27x26m_12parts.obj", "scan the building"},
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Row {
  std::vector<double> cd[3], fs[3];  // ours, observed, hull
  std::vector<double> request_bytes, response_bytes, codec_ms, predict_ms;
  int ours_beats_both_cd = 0, trials = 0;
};

// --dump with --replay: one mesh as a Wavefront OBJ (1-based vertex indices).
void write_obj(const std::string& path, const prediction::PredictedSurface& surface) {
  std::ofstream out(path);
  for (const auto& v : surface.vertices) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : surface.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  if (!out) std::fprintf(stderr, "bench_prediction: --dump: could not write %s\n", path.c_str());
}

// --replay: see the header.
int replay(const std::string& dir, prediction::GeometricPredictorConfig config, const char* dump,
           const test::TrueOuterSurface* truth, float normal_radius) {
  std::map<std::uint64_t, std::filesystem::path> files;
  std::error_code listed;
  for (const auto& entry : std::filesystem::directory_iterator(dir, listed)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("request-", 0) != 0 || entry.path().extension() != ".req") continue;
    files.emplace(std::strtoull(name.c_str() + 8, nullptr, 10), entry.path());
  }
  if (listed || files.empty()) {
    std::fprintf(stderr, "bench_prediction: --replay: no request-<id>.req files in %s%s%s\n", dir.c_str(), listed ? ": " : "",
                 listed ? listed.message().c_str() : "");
    return 1;
  }
  std::printf("%-7s %-12s %-6s %-6s %-8s %-8s %-8s %-8s %-8s %-8s %-8s %-8s %-8s %-8s %-8s\n", "request", "cells", "rise", "held", "prior", "rays",
              "map_free", "silhouet", "depth", "solid", "opening", "op_held", "seen_mt", "points", "triangles");
  std::size_t replayed = 0, swings = 0, failed = 0;
  double previous_solid = 0;
  std::vector<test::MeshFidelity> fidelity;  // --truth: one per prediction
  prediction::GeometricPredictor predictor(config);
  for (const auto& [id, path] : files) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    prediction::PredictionRequest request;
    if (auto s = prediction::decode_request(bytes, request); !s.is_ok()) {
      std::printf("%-7llu not decoded: %s\n", static_cast<unsigned long long>(id), s.message().c_str());
      ++failed;
      continue;
    }
    prediction::PredictedSurface out;
    if (auto s = predictor.predict(request, out); !s.is_ok()) {
      std::printf("%-7llu failed: %s\n", static_cast<unsigned long long>(id), s.message().c_str());
      ++failed;
      continue;
    }
    if (dump != nullptr || truth != nullptr) prediction::denormalise(request.normalisation, out);
    if (dump != nullptr) write_obj(std::string(dump) + "/prediction-" + std::to_string(id) + ".obj", out);
    if (truth != nullptr && !out.triangles.empty()) {
      const test::MeshFidelity f = truth->compare(planning::SurfaceMesh{out.vertices, out.triangles}, normal_radius);
      std::printf("%-7llu planner mesh %.0f m2, %.0f %% within %.1f m of the truth; normals off there by %.0f / %.0f deg (p50 / p90), %.0f %% by more than 30\n",
                  static_cast<unsigned long long>(id), f.area_m2, 100 * f.near_share, double(test::TrueOuterSurface::kNearM),
                  f.normal_error_p50_deg, f.normal_error_p90_deg, 100 * f.normal_over_30_share);
      fidelity.push_back(f);
    }
    const prediction::GeometricPredictionStats& st = predictor.last_stats();
    const std::string cells = std::to_string(st.cells[0]) + "x" + std::to_string(st.cells[1]) + "x" + std::to_string(st.cells[2]);
    std::printf("%-7llu %-12s %-6.3f %-6.3f %-8zu %-8zu %-8zu %-8zu %-8zu %-8zu %-8zu %-8zu %-8zu %-8zu %-8zu\n", static_cast<unsigned long long>(id),
                cells.c_str(), st.masked_rise, st.masked_rise_held, st.prior_cells, st.free_carved, st.map_free_carved, st.silhouette_carved,
                st.depth_carved, st.solid_cells, st.opening_filled, st.opening_held, st.seen_but_empty, out.points.size(), out.triangles.size());
    if (replayed > 0 && std::abs(double(st.solid_cells) - previous_solid) > 0.1 * previous_solid) ++swings;
    previous_solid = double(st.solid_cells);
    ++replayed;
  }
  std::printf("replayed %zu requests (%zu failed); the solid changed by more than 10 %% from one to the next %zu times\n", replayed,
              failed, swings);
  const auto median_of = [&](double test::MeshFidelity::*field) {
    std::vector<double> values;
    for (const test::MeshFidelity& f : fidelity) values.push_back(f.*field);
    return median(values);
  };
  if (!fidelity.empty())
    std::printf("planner mesh against the truth, medians over %zu predictions: %.0f m2, %.0f %% near, normals off by %.0f / %.0f deg (p50 / p90), "
                "%.0f %% by more than 30\n",
                fidelity.size(), median_of(&test::MeshFidelity::area_m2), 100 * median_of(&test::MeshFidelity::near_share),
                median_of(&test::MeshFidelity::normal_error_p50_deg), median_of(&test::MeshFidelity::normal_error_p90_deg),
                100 * median_of(&test::MeshFidelity::normal_over_30_share));
  return failed == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int meshes_refused = 0;
  int trials = 8;
  bool verbose = false, mask_rise = true, depth_consensus = false;
  int rise_persistence = prediction::GeometricPredictorConfig{}.rise_persistence;
  int closure_hold = prediction::GeometricPredictorConfig{}.closure_hold;
  double depth_per_width = prediction::GeometricPredictorConfig{}.depth_per_width;
  int carving_rounds = prediction::GeometricPredictorConfig{}.carving_rounds;
  double min_opening = prediction::GeometricPredictorConfig{}.planning_min_opening;
  const char* only = nullptr;
  const char* dump = nullptr;
  const char* replay_dir = nullptr;
  const char* mount = "inverted";
  const char* truth_mesh = nullptr;
  const char* truth_at = "0,0,0";
  float normal_radius = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--trials") == 0 && i + 1 < argc) trials = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc) only = argv[++i];
    else if (std::strcmp(argv[i], "--verbose") == 0) verbose = true;
    else if (std::strcmp(argv[i], "--no-mask-rise") == 0) mask_rise = false;
    else if (std::strcmp(argv[i], "--depth-consensus") == 0) depth_consensus = true;
    else if (std::strcmp(argv[i], "--rise-persistence") == 0 && i + 1 < argc) rise_persistence = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--closure-hold") == 0 && i + 1 < argc) closure_hold = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--depth-per-width") == 0 && i + 1 < argc) depth_per_width = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--carving-rounds") == 0 && i + 1 < argc) carving_rounds = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--min-opening") == 0 && i + 1 < argc) min_opening = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--dump") == 0 && i + 1 < argc) dump = argv[++i];
    else if (std::strcmp(argv[i], "--replay") == 0 && i + 1 < argc) replay_dir = argv[++i];
    else if (std::strcmp(argv[i], "--lidar-mount") == 0 && i + 1 < argc) mount = argv[++i];
    else if (std::strcmp(argv[i], "--truth") == 0 && i + 1 < argc) truth_mesh = argv[++i];
    else if (std::strcmp(argv[i], "--truth-at") == 0 && i + 1 < argc) truth_at = argv[++i];
    else if (std::strcmp(argv[i], "--normal-radius") == 0 && i + 1 < argc) normal_radius = float(std::atof(argv[++i]));
  }
  if (replay_dir != nullptr) {
    hal::LidarMount m{};
    if (!hal::lidar_mount_from_name(mount, m)) {
      std::fprintf(stderr, "bench_prediction: --lidar-mount: expected upright or inverted, got '%s'\n", mount);
      return 1;
    }
    // As flyco-sim configures the ground's predictor for the mount.
    const hal::ElevationBand band = hal::body_elevation_band(m);
    prediction::GeometricPredictorConfig config;
    config.observer_min_elevation_deg = band.min_deg;
    config.observer_max_elevation_deg = band.max_deg;
    config.depth_by_consensus = depth_consensus;
    config.rise_to_masks = mask_rise;
    config.rise_persistence = rise_persistence;
    config.closure_hold = closure_hold;
    config.depth_per_width = depth_per_width;
    config.carving_rounds = carving_rounds;
    config.planning_min_opening = min_opening;
    std::unique_ptr<test::TrueOuterSurface> truth;
    if (truth_mesh != nullptr) {
      Eigen::Vector3f at;
      if (std::sscanf(truth_at, "%f,%f,%f", &at.x(), &at.y(), &at.z()) != 3 || !at.allFinite()) {
        std::fprintf(stderr, "bench_prediction: --truth-at: expected X,Y,Z in metres, got '%s'\n", truth_at);
        return 1;
      }
      planning::SurfaceMesh mesh;
      if (auto s = test::load_surface(truth_mesh, mesh, at); !s.is_ok()) {
        std::fprintf(stderr, "bench_prediction: --truth %s: %s\n", truth_mesh, s.message().c_str());
        return 1;
      }
      truth = std::make_unique<test::TrueOuterSurface>(mesh);
    }
    return replay(replay_dir, config, dump, truth.get(), normal_radius);
  }
  const std::string data = std::string(FLYCO_SOURCE_DIR) + "/../shared/data/structures/";
  std::printf("%-16s | %-15s | %-15s | %-15s | %-8s | %-9s %-9s %-9s %-9s\n", "structure", "ours CD / F", "observed CD / F",
              "hull CD / F", "ours<both", "req KB", "resp KB", "codec ms", "pred ms");
  std::vector<double> all_codec, all_predict, all_request;
  for (const auto& s : kStructures) {
    if (only != nullptr && std::strcmp(only, s.name) != 0) continue;
    hal::sim::World world;
    std::uint32_t target = 0;
    if (auto st = world.load_mesh(data + s.file, s.name, hal::sim::ObjectRole::kTarget, {}, target); !st.is_ok()) {
      std::fprintf(stderr, "%s\n", st.message().c_str());
      return 1;
    }
    world.add_ground(500);
    if (auto st = world.commit(); !st.is_ok()) return 1;
    const bench::StructureViews views = bench::render_views(world, target, 32);
    std::vector<Eigen::Vector3f> truth_all;
    for (const auto& v : views.views) truth_all.insert(truth_all.end(), v.target_points.begin(), v.target_points.end());
    const auto truth = bench::random_subset(truth_all, 16384, 1);
    const bench::ShapeScorer scorer(truth);

    Row row;
    std::mt19937 rng(17);
    // One predictor per structure, as the ground service keeps one. The observers here are the
    // render cameras, which saw the whole structure from 2R.
    prediction::GeometricPredictorConfig predictor_config;
    predictor_config.observer_range = 4.0 * views.radius;
    predictor_config.observer_min_elevation_deg = -90;
    predictor_config.observer_max_elevation_deg = 90;
    predictor_config.rise_to_masks = mask_rise;
    predictor_config.depth_by_consensus = depth_consensus;
    // The trials are unrelated requests, not a flight's sequence: each one's masks decide.
    predictor_config.rise_persistence = 1;
    prediction::GeometricPredictor predictor(predictor_config);
    for (int trial = 0; trial < trials; ++trial) {
      std::vector<int> order(views.views.size());
      std::iota(order.begin(), order.end(), 0);
      std::shuffle(order.begin(), order.end(), rng);
      const int k = std::uniform_int_distribution<int>(1, 8)(rng);
      std::vector<Eigen::Vector3f> seen, observers;
      std::vector<perception::SegmentedFrame> frames;
      for (int i = 0; i < k; ++i) {
        const auto& v = views.views[std::size_t(order[std::size_t(i)])];
        seen.insert(seen.end(), v.target_points.begin(), v.target_points.end());
        frames.push_back(v.frame);
        observers.push_back(v.position);
      }
      const auto voxels = bench::voxel_centres(seen, 0.1F);
      if (voxels.size() < 64) continue;
      bench::SeenFreeSpace free_space(views.centre, 1.6F * views.radius, 0.25F);
      for (int i = 0; i < k; ++i) free_space.add_view(views.views[std::size_t(order[std::size_t(i)])], 3.0F * views.radius);
      prediction::RequestBuilder builder;
      prediction::PredictionRequest request;
      const std::string text = s.text;
      prediction::RequestInputs inputs{voxels, frames, observers, 0.0, &text, {}, std::uint64_t(trial + 1), 0};
      inputs.is_free = [&free_space](const Eigen::Vector3d& p) { return free_space.is_free(p); };
      if (!builder.build(inputs, request).is_ok()) continue;
      // The observed baseline is what the predictor is given: the request's sampled points.
      std::vector<Eigen::Vector3f> observed;
      for (const auto& p : request.points) observed.push_back(request.normalisation.to_world(p).cast<float>());

      auto t0 = std::chrono::steady_clock::now();
      std::vector<std::uint8_t> bytes;
      prediction::PredictionRequest received;
      if (!prediction::encode_request(request, bytes).is_ok() || !prediction::decode_request(bytes, received).is_ok()) return 1;
      row.codec_ms.push_back(ms_since(t0));
      row.request_bytes.push_back(double(bytes.size()));


      prediction::PredictionResponse response;
      t0 = std::chrono::steady_clock::now();
      if (auto st = predictor.predict(received, response.surface); !st.is_ok()) {
        std::fprintf(stderr, "%s: %s\n", s.name, st.message().c_str());
        continue;
      }
      row.predict_ms.push_back(ms_since(t0));
      // The planner takes the mesh only if its own check passes.
      if (!planning::check_mesh({response.surface.vertices, response.surface.triangles}).is_ok()) ++meshes_refused;
      response.normalisation = received.normalisation;
      if (!prediction::encode_response(response, bytes).is_ok()) return 1;
      row.response_bytes.push_back(double(bytes.size()));
      prediction::denormalise(received.normalisation, response.surface);

      std::vector<Eigen::Vector3f> hull_v;
      std::vector<std::array<std::uint32_t, 3>> hull_t;
      bench::convex_hull(observed, hull_v, hull_t);
      const bench::ShapeScore score[3] = {scorer.score(bench::random_subset(response.surface.points, 16384, 2)),
                                          scorer.score(observed),
                                          scorer.score(bench::sample_mesh(hull_v, hull_t, 16384, 4))};
      for (int m = 0; m < 3; ++m) {
        row.cd[m].push_back(score[m].chamfer_l1_x1000);
        row.fs[m].push_back(score[m].fscore);
      }
      if (dump != nullptr) {
        // Side (x-z) and top (x-y) views: truth grey, observed green, prediction red.
        const int size = 500;
        cv::Mat3b img(size, 3 * size, cv::Vec3b(255, 255, 255));
        const float scale = float(size) / (2.4F * views.radius);
        auto draw = [&](const std::vector<Eigen::Vector3f>& pts, cv::Vec3b colour) {
          for (const auto& p : pts) {
            const Eigen::Vector3f q = p - views.centre;
            const int x = int(size / 2 + q.x() * scale);
            const int side_y = int(size / 2 - q.z() * scale), top_y = int(size / 2 - q.y() * scale);
            if (x >= 0 && x < size && side_y >= 0 && side_y < size) img(side_y, x) = colour;
            if (x >= 0 && x < size && top_y >= 0 && top_y < size) img(top_y, x + size) = colour;
            const int yx = int(size / 2 + q.y() * scale);
            if (yx >= 0 && yx < size && side_y >= 0 && side_y < size) img(side_y, yx + 2 * size) = colour;
          }
        };
        draw(truth, {190, 190, 190});
        // Predicted points coloured by their distance to the truth: blue near, red far.
        const planning::PointKdTree truth_tree = [&] {
          planning::PointKdTree t;
          t.build(truth);
          return t;
        }();
        std::vector<Eigen::Vector3f> near, far;
        for (const auto& p : response.surface.points) {
          ((truth[truth_tree.nearest(p)] - p).norm() > 0.03F * views.radius ? far : near).push_back(p);
        }
        draw(near, {230, 120, 0});
        draw(far, {0, 0, 230});
        draw(observed, {0, 160, 0});
        cv::imwrite(std::string(dump) + "/" + s.name + "_" + std::to_string(trial) + ".png", img);
      }
      if (verbose) {
        const auto& st = predictor.last_stats();
        std::printf("  views %d: cells %dx%dx%d prior %zu free-rays %zu map-free %zu silhouette %zu depth %zu observed %zu solid %zu "
                    "floaters %zu rays %zu blocked %zu | ours %.1f/%.3f (p %.1f r %.1f) obs %.1f/%.3f (p %.1f r %.1f) hull %.1f/%.3f pts %zu tris %zu | ms prior %.0f free %.0f silh %.0f clean %.0f mesh+vis %.0f dense %.0f\n",
                    k, st.cells[0], st.cells[1], st.cells[2], st.prior_cells, st.free_carved, st.map_free_carved,
                    st.silhouette_carved, st.depth_carved, st.observed_cells, st.solid_cells, st.floaters_removed, st.rays, st.rays_blocked,
                    score[0].chamfer_l1_x1000, score[0].fscore, score[0].precision_x1000, score[0].recall_x1000, score[1].chamfer_l1_x1000, score[1].fscore, score[1].precision_x1000, score[1].recall_x1000,
                    score[2].chamfer_l1_x1000, score[2].fscore, response.surface.points.size(), response.surface.triangles.size(), st.ms_prior, st.ms_free_space,
                    st.ms_silhouettes, st.ms_cleanup, st.ms_mesh_and_visibility, st.ms_densify);
      }
      row.ours_beats_both_cd += (score[0].chamfer_l1_x1000 < score[1].chamfer_l1_x1000 &&
                                 score[0].chamfer_l1_x1000 < score[2].chamfer_l1_x1000)
                                    ? 1
                                    : 0;
      ++row.trials;
    }
    auto mean = [](const std::vector<double>& v) {
      double m = 0;
      for (double x : v) m += x;
      return v.empty() ? 0 : m / double(v.size());
    };
    std::printf("%-16s | %6.1f / %.3f  | %6.1f / %.3f  | %6.1f / %.3f  | %3d/%-4d | %-9.1f %-9.1f %-9.2f %-9.1f\n", s.name,
                mean(row.cd[0]), mean(row.fs[0]), mean(row.cd[1]), mean(row.fs[1]), mean(row.cd[2]), mean(row.fs[2]),
                row.ours_beats_both_cd, row.trials, median(row.request_bytes) / 1024, median(row.response_bytes) / 1024,
                median(row.codec_ms), median(row.predict_ms));
    std::fflush(stdout);
    all_codec.insert(all_codec.end(), row.codec_ms.begin(), row.codec_ms.end());
    all_predict.insert(all_predict.end(), row.predict_ms.begin(), row.predict_ms.end());
    all_request.insert(all_request.end(), row.request_bytes.begin(), row.request_bytes.end());
  }
  std::printf("all: planner meshes refused by check_mesh: %d\n", meshes_refused);
  std::printf("all: request median %.1f KB (max %.1f), encode+decode median %.2f ms, prediction median %.1f ms (max %.1f)\n",
              median(all_request) / 1024, all_request.empty() ? 0 : *std::max_element(all_request.begin(), all_request.end()) / 1024,
              median(all_codec), median(all_predict),
              all_predict.empty() ? 0 : *std::max_element(all_predict.begin(), all_predict.end()));
  return 0;
}
