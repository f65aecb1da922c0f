// SPDX-License-Identifier: Apache-2.0
// The mesher's watertight guarantee and the geometric predictor on a box seen from one side:
// the hidden half is completed, the observed points stay where they were, and the planner's
// mesh passes its own checks.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <opencv2/imgproc.hpp>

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

// The block of box_target.hpp seen on its front and the near halves of its ends (no roof), so
// that the volume behind the front is hidden, with two frames: one broadside (-y) and one
// end-on (-x). End-on, the silhouette is 10 m thick (the block's height) while the block runs
// 20 m away from the camera, so that view alone limits the hidden depth to about 15 m and
// carves the far end's interior; broadside, the depth is 6 m against a 20 m wide silhouette.
struct TwoViewBlock {
  PredictionRequest request;
  planning::SurfaceMesh predicted(const GeometricPredictorConfig& c, GeometricPredictionStats& stats) const {
    GeometricPredictor predictor(c);
    PredictedSurface out;
    EXPECT_TRUE(predictor.predict(request, out).is_ok());
    stats = predictor.last_stats();
    planning::SurfaceMesh world = as_planner_mesh(out.vertices, out.triangles);
    for (auto& v : world.vertices) v = request.normalisation.to_world(v).cast<float>();
    return world;
  }
};

TwoViewBlock two_view_block() {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<Eigen::Vector3f> seen;
  for (int i = 0; i < 4000; ++i) {
    const float a = u(rng), b = u(rng);
    if (i % 2 == 0) seen.emplace_back(-10 + a * 20, -6, b * 10);                   // front
    else seen.emplace_back(b < 0.5F ? -10.0F : 10.0F, -6 + a * 6, u(rng) * 10);  // ends, near half
  }
  TwoViewBlock t;
  PredictionRequest& r = t.request;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : seen) c += p.cast<double>();
  c /= double(seen.size());
  double radius = 0;
  for (const auto& p : seen) radius = std::max(radius, (p.cast<double>() - c).norm());
  r.normalisation = {c, radius};
  for (const auto& p : seen) r.points.push_back(r.normalisation.to_local(p.cast<double>()));
  for (const Eigen::Vector3d& o : {Eigen::Vector3d(0, -30, 5), Eigen::Vector3d(-30, -3, 5)})
    r.observers.push_back(r.normalisation.to_local(o));
  r.ground_z = float((0 - c.z()) / radius);
  // A pinhole at `at` (world) with its optical axis `forward` and image down along -z; the
  // mask is the true block's silhouette (the convex hull of its projected corners).
  const auto frame = [&](const Eigen::Vector3d& at, const Eigen::Vector3d& forward, RequestCamera& camera, cv::Mat1b& mask) {
    Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d down(0, 0, -1), right = down.cross(forward);
    world_from_camera.linear().col(0) = right;
    world_from_camera.linear().col(1) = down;
    world_from_camera.linear().col(2) = forward;
    world_from_camera.translation() = at;
    camera.intrinsics = {160, 120, 100, 100, 80, 60};
    camera.local_from_camera = r.normalisation.to_local(world_from_camera);
    std::vector<cv::Point> corners;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d w((k & 1) ? 10 : -10, (k & 2) ? 6 : -6, (k & 4) ? 10 : 0);
      const Eigen::Vector3d p = world_from_camera.inverse() * w;
      corners.emplace_back(int(std::lround(100 * p.x() / p.z() + 80)), int(std::lround(100 * p.y() / p.z() + 60)));
    }
    std::vector<cv::Point> hull;
    cv::convexHull(corners, hull);
    mask = cv::Mat1b(120, 160, std::uint8_t{0});
    cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  };
  frame({0, -40, 5}, {0, 1, 0}, r.camera, r.mask);
  r.image = cv::Mat3b(r.mask.size(), cv::Vec3b(0, 0, 0));
  r.silhouettes.emplace_back();
  frame({-45, -3, 5}, {1, 0, 0}, r.silhouettes.back().camera, r.silhouettes.back().mask);
  return t;
}

TEST(GeometricPredictor, ByConsensusTheWidestViewKeepsHiddenDepthThatANarrowOneWouldCarve) {
  const TwoViewBlock block = two_view_block();
  GeometricPredictorConfig any_view, consensus;
  any_view.depth_by_consensus = false;
  consensus.depth_by_consensus = true;
  GeometricPredictionStats any_stats, consensus_stats;
  planning::MeshCheck any_report, consensus_report;
  ASSERT_TRUE(planning::check_mesh(block.predicted(any_view, any_stats), &any_report).is_ok());
  ASSERT_TRUE(planning::check_mesh(block.predicted(consensus, consensus_stats), &consensus_report).is_ok());
  EXPECT_GT(any_stats.depth_carved, 0U) << "the end-on view carves the far end's interior";
  EXPECT_LT(consensus_stats.depth_carved, any_stats.depth_carved / 4);
  // The hidden half of the block (20 x 6 x 10 m behind the front's near half) stays whole.
  EXPECT_GT(consensus_report.volume, any_report.volume);
  EXPECT_GT(consensus_report.volume, 0.8 * 20 * 6 * 10);
}

// A house 12 x 8 m with 4 m walls under a gable roof whose ridge runs along x at 7 m, every
// face sampled (0.25 m), normalised as the request builder does. No observer and no view: only
// the map's free space can carve the footprint's prism down to the roof.
struct GableHouse {
  PredictionRequest request;
  static float roof_z(float y) { return 7.0F - 0.75F * std::abs(y); }  // 3 m over 4 m
  static float top_z(float y) { return std::abs(y) <= 4.0F ? roof_z(y) : 4.0F; }
};

GableHouse gable_house() {
  std::vector<Eigen::Vector3f> world;
  const float step = 0.25F;
  for (float x = -6; x <= 6.001F; x += step)
    for (float z = 0; z <= 4.001F; z += step) world.emplace_back(x, -4.0F, z), world.emplace_back(x, 4.0F, z);
  for (float y = -4; y <= 4.001F; y += step)
    for (float z = 0; z <= GableHouse::roof_z(y) + 0.001F; z += step) world.emplace_back(-6.0F, y, z), world.emplace_back(6.0F, y, z);
  for (float x = -6; x <= 6.001F; x += step)
    for (float y = -4; y <= 4.001F; y += step) world.emplace_back(x, y, GableHouse::roof_z(y));
  GableHouse h;
  PredictionRequest& r = h.request;
  r.normalisation = {Eigen::Vector3d(0, 0, 3.5), 9.0};
  for (const auto& p : world) r.points.push_back(r.normalisation.to_local(p.cast<double>()));
  r.ground_z = float(r.normalisation.to_local(Eigen::Vector3d::Zero()).z());
  return h;
}

// The map's grid of what it saw empty: 0.5 m cells wholly above the roof (and its eaves) or
// beyond the walls, over the house and 2 m round it, in the request's normalised frame.
FreeSpaceGrid free_around(const GableHouse& h) {
  const Normalisation& n = h.request.normalisation;
  const float cell = 0.5F;
  const Eigen::Vector3f lo(-8, -6, 0), hi(8, 6, 10);
  FreeSpaceGrid f;
  f.origin = n.to_local(lo.cast<double>());
  f.cell = float(cell / n.scale);
  f.nx = int((hi.x() - lo.x()) / cell), f.ny = int((hi.y() - lo.y()) / cell), f.nz = int((hi.z() - lo.z()) / cell);
  f.free.assign(std::size_t(f.nx) * f.ny * f.nz, 0);
  for (int k = 0; k < f.nz; ++k)
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) {
        const Eigen::Vector3f c0 = lo + cell * Eigen::Vector3f(float(i), float(j), float(k)), c1 = c0 + Eigen::Vector3f::Constant(cell);
        const bool beside = c1.x() < -6 || c0.x() > 6 || c1.y() < -4 || c0.y() > 4;
        const bool above = c0.z() > std::max(GableHouse::top_z(c0.y()), GableHouse::top_z(c1.y()));
        f.free[(std::size_t(k) * f.ny + j) * f.nx + i] = (beside || above) ? 1 : 0;
      }
  return f;
}

// Predicted points (world) more than `margin` above the roof, over the house's footprint.
std::size_t points_above_the_roof(const PredictionRequest& r, const PredictedSurface& out, float margin) {
  std::size_t n = 0;
  for (const auto& p : out.points) {
    const Eigen::Vector3f w = r.normalisation.to_world(p).cast<float>();
    if (std::abs(w.x()) < 5.5F && std::abs(w.y()) < 3.5F && w.z() > GableHouse::roof_z(w.y()) + margin) ++n;
  }
  return n;
}

// The house row's tail (issue 8, session 42): the footprint's prism stood 1-3 m over the eaves of
// a gable roof, where no camera view could see the surface the planner kept sending it to.
TEST(GeometricPredictor, SpaceTheMapSawEmptyCarvesThePrismDownToAGableRoof) {
  const GableHouse house = gable_house();
  GeometricPredictor without_map;
  PredictedSurface plain;
  ASSERT_TRUE(without_map.predict(house.request, plain).is_ok());
  EXPECT_GT(points_above_the_roof(house.request, plain, 1.0F), 100U) << "no evidence: the prism over the eaves stays";

  PredictionRequest r = house.request;
  r.free_space = free_around(house);
  GeometricPredictor with_map;
  PredictedSurface carved;
  const auto s = with_map.predict(r, carved);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_GT(with_map.last_stats().map_free_carved, 0U);
  EXPECT_EQ(points_above_the_roof(r, carved, 1.0F), 0U) << "the space seen empty holds no predicted surface";
  for (std::size_t i = 0; i < r.points.size(); ++i) ASSERT_EQ(carved.points[i], r.points[i]) << "observed points stay";
  planning::SurfaceMesh world = as_planner_mesh(carved.vertices, carved.triangles);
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
