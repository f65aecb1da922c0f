// SPDX-License-Identifier: Apache-2.0
// The mesher's watertight guarantee and the geometric predictor on a box seen from one side:
// the hidden half is completed, the observed points stay where they were, and the planner's
// mesh passes its own checks.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "box_target.hpp"
#include "flyco/planning/surface_mesh.hpp"
#include "flyco/prediction/geometric_predictor.hpp"
#include "flyco/prediction/wire_codec.hpp"

namespace flyco::prediction {
namespace {

planning::SurfaceMesh as_planner_mesh(const std::vector<Eigen::Vector3f>& v, const std::vector<std::array<std::uint32_t, 3>>& t) {
  planning::SurfaceMesh m;
  m.vertices = v;
  m.triangles = t;
  return m;
}

TEST(SolidMesher, RandomSolidsMeshClosedAndManifoldOnceDiagonalsAreFilled) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    VoxelGrid g;
    g.reset(Eigen::Vector3f::Zero(), 0.1F, 12, 10, 9);
    for (auto& v : g.value) v = std::bernoulli_distribution(0.45)(rng) ? 1 : 0;
    fill_diagonal_squares(g);
    SolidMesh mesh;
    mesh_solid(g, mesh);
    planning::MeshCheck report;
    const auto s = planning::check_mesh(as_planner_mesh(mesh.vertices, mesh.triangles), &report);
    ASSERT_TRUE(s.is_ok()) << "trial " << trial << ": " << s.message();
    EXPECT_EQ(report.boundary_edges, 0U);
    EXPECT_EQ(report.non_manifold_edges, 0U);
    EXPECT_GT(report.volume, 0) << "outward facing";
  }
}

TEST(SolidMesher, ABlockMeshesToItsVolume) {
  VoxelGrid g;
  g.reset(Eigen::Vector3f::Zero(), 0.5F, 10, 10, 10);
  for (int k = 2; k < 8; ++k)
    for (int j = 2; j < 8; ++j)
      for (int i = 2; i < 8; ++i) g.at(i, j, k) = 1;
  SolidMesh mesh;
  mesh_solid(g, mesh, {0});
  planning::MeshCheck report;
  ASSERT_TRUE(planning::check_mesh(as_planner_mesh(mesh.vertices, mesh.triangles), &report).is_ok());
  // Surface nets through the face midpoints of a 6-cell block: a 6 x 6 x 6 cell box with its
  // edges and corners cut, between the inner (5 cells) and the outer (6 cells) box.
  EXPECT_GT(report.volume, std::pow(5 * 0.5, 3));
  EXPECT_LT(report.volume, std::pow(6 * 0.5, 3));
}

// The shared block seen from one side, as a request (normalised as the request builder does).
PredictionRequest one_sided_box(std::vector<Eigen::Vector3f>& hidden_truth) {
  const test::BoxTarget box = test::one_sided_box();
  hidden_truth = box.hidden_back;
  PredictionRequest r;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : box.seen) c += p.cast<double>();
  c /= double(box.seen.size());
  double radius = 0;
  for (const auto& p : box.seen) radius = std::max(radius, (p.cast<double>() - c).norm());
  r.normalisation = {c, radius};
  for (std::size_t i = 0; i < box.seen.size(); i += 2) r.points.push_back(r.normalisation.to_local(box.seen[i].cast<double>()));
  for (const auto& o : box.observers) r.observers.push_back(r.normalisation.to_local(o.cast<double>()));
  r.ground_z = float((0 - c.z()) / radius);
  return r;
}

TEST(GeometricPredictor, CompletesTheHiddenSideAndKeepsTheObservedPoints) {
  std::vector<Eigen::Vector3f> hidden;
  const PredictionRequest r = one_sided_box(hidden);
  GeometricPredictor predictor;
  PredictedSurface out;
  const auto s = predictor.predict(r, out);
  ASSERT_TRUE(s.is_ok()) << s.message();
  // Every observed point is in the output unchanged.
  ASSERT_GE(out.points.size(), r.points.size());
  for (std::size_t i = 0; i < r.points.size(); ++i) ASSERT_EQ(out.points[i], r.points[i]);
  // The planner takes the mesh.
  planning::SurfaceMesh world = as_planner_mesh(out.vertices, out.triangles);
  for (auto& v : world.vertices) v = r.normalisation.to_world(v).cast<float>();
  planning::MeshCheck report;
  const auto check = planning::check_mesh(world, &report);
  ASSERT_TRUE(check.is_ok()) << check.message();
  EXPECT_LE(out.triangles.size(), GeometricPredictorConfig{}.max_mesh_triangles);
  // And still takes it after the trip to the drone: the response's 16-bit coordinates must not
  // merge two vertices, as snapping stacked wall vertices onto a roof could.
  PredictionResponse response;
  response.request_id = 1;
  response.normalisation = r.normalisation;
  response.surface = out;
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_response(response, bytes).is_ok());
  PredictionResponse received;
  ASSERT_TRUE(decode_response(bytes, received).is_ok());
  denormalise(received.normalisation, received.surface);
  const auto after_link = planning::check_mesh(as_planner_mesh(received.surface.vertices, received.surface.triangles));
  EXPECT_TRUE(after_link.is_ok()) << after_link.message();
  // The back wall, never observed, has predicted points near it: the mean distance from the
  // hidden truth to the prediction is well under a metre (the box is 12 m deep).
  double sum = 0;
  for (const auto& h : hidden) {
    float best = 1e9F;
    for (const auto& p : out.points) best = std::min(best, (r.normalisation.to_world(p).cast<float>() - h).norm());
    sum += best;
  }
  EXPECT_LT(sum / double(hidden.size()), 1.0) << "metres from the hidden back wall to the prediction";
  // Spacing near rho_min = 0.5 m: the predicted area is sampled, not a few points.
  EXPECT_GT(out.points.size(), r.points.size() + 400);
}

TEST(GeometricPredictor, ARecordedRequestWhoseSnappingNeedsManyRoundsGivesAMeshThePlannerTakes) {
  // tests/data/prediction/SOURCE.txt: four rounds of restoring thin triangles left six.
  std::ifstream in(std::string(FLYCO_SOURCE_DIR) + "/tests/data/prediction/fire_station_seed1_56s.req", std::ios::binary);
  ASSERT_TRUE(in.good());
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  PredictionRequest r;
  const auto decoded = decode_request(bytes, r);
  ASSERT_TRUE(decoded.is_ok()) << decoded.message();
  GeometricPredictor predictor;
  PredictedSurface out;
  ASSERT_TRUE(predictor.predict(r, out).is_ok());
  planning::SurfaceMesh world = as_planner_mesh(out.vertices, out.triangles);
  for (auto& v : world.vertices) v = r.normalisation.to_world(v).cast<float>();
  const auto check = planning::check_mesh(world);
  EXPECT_TRUE(check.is_ok()) << check.message();
}

TEST(GeometricPredictor, RefusesARequestWithTooFewPoints) {
  PredictionRequest r;
  r.points.assign(5, Eigen::Vector3f::Zero());
  GeometricPredictor predictor;
  PredictedSurface out;
  EXPECT_NE(predictor.predict(r, out).message().find("need 16"), std::string::npos);
}

}  // namespace
}  // namespace flyco::prediction
