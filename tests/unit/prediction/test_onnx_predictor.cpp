// SPDX-License-Identifier: Apache-2.0
// The learned-model slot with a model written by the test (no weights can be downloaded here):
// a "completion network" that mirrors the input points across the x-z plane and appends the
// mirror, so a box seen from one side comes back whole. Checks that the contract's tensors go
// in, that the output becomes dense points and a closed mesh, and that bad files and names
// fail with a clear error.
#include <gtest/gtest.h>

#include <unistd.h>

#include "box_target.hpp"
#include "flyco/planning/surface_mesh.hpp"
#include "flyco/prediction/onnx_predictor.hpp"
#include "flyco/prediction/request_builder.hpp"
#include "tiny_onnx.hpp"

namespace flyco::prediction {
namespace {

std::string temp_file(const char* stem) { return std::string("/tmp/flyco-") + stem + "-" + std::to_string(getpid()) + ".onnx"; }

bool write_mirror_model(const std::string& path, int n) {
  test::Proto graph;
  graph.message(1, test::node("Mul", {"points", "flip"}, {"mirrored"}));
  graph.message(1, test::node("Concat", {"points", "mirrored"}, {"completion"}, {test::int_attribute("axis", 1)}));
  graph.bytes(2, "mirror_completion");
  // Full-size (OpenCV 4.6's importer does not broadcast a [1, 1, 3] factor over 3-D inputs).
  std::vector<float> flip;
  for (int i = 0; i < n; ++i) flip.insert(flip.end(), {1.0F, -1.0F, 1.0F});
  graph.message(5, test::initializer("flip", {1, n, 3}, flip));
  graph.message(11, test::value_info("points", {1, n, 3}));
  graph.message(12, test::value_info("completion", {1, 2 * n, 3}));
  return test::write_model(path, graph);
}

// The box target centred on y = 0 (so the mirror is its hidden half), as a request.
PredictionRequest box_request() {
  const test::BoxTarget box = test::one_sided_box(3000);
  RequestBuilder builder;
  PredictionRequest r;
  EXPECT_TRUE(builder.build({box.seen, {}, box.observers, 0.0, nullptr, {}, 1, 0}, r).is_ok());
  // Move the normalised frame's origin to y = 0 of the box so the mirror plane is its middle.
  const float shift = float(r.normalisation.centroid.y() / r.normalisation.scale);
  for (auto& p : r.points) p.y() += shift;
  r.normalisation.centroid.y() = 0;
  return r;
}

TEST(OnnxPredictor, RunsAModelWithThePaperContractAndMeshesItsOutput) {
  const std::string path = temp_file("mirror");
  ASSERT_TRUE(write_mirror_model(path, 2048));
  OnnxPredictorConfig config;
  config.model_path = path;
  config.image_input = "";  // this model has no image or camera branch
  config.camera_input = "";
  std::unique_ptr<OnnxPredictor> predictor;
  const auto loaded = OnnxPredictor::load(config, predictor);
  ASSERT_TRUE(loaded.is_ok()) << loaded.message();
  EXPECT_EQ(predictor->name(), "onnx:" + path);
  const PredictionRequest r = box_request();
  PredictedSurface out;
  const auto s = predictor->predict(r, out);
  ASSERT_TRUE(s.is_ok()) << s.message();
  // The mirrored half is there: points on the far side (y > 0) as well as the near one.
  std::size_t far = 0;
  for (const auto& p : out.points) far += p.y() > 0.2F ? 1 : 0;
  EXPECT_GT(far, 1000U);
  planning::SurfaceMesh world;
  world.vertices = out.vertices;
  world.triangles = out.triangles;
  const auto check = planning::check_mesh(world);
  EXPECT_TRUE(check.is_ok()) << check.message();
  std::remove(path.c_str());
}

TEST(OnnxPredictor, BadFilesAndNamesFailClearly) {
  std::unique_ptr<OnnxPredictor> predictor;
  OnnxPredictorConfig config;
  config.model_path = "/nonexistent/model.onnx";
  EXPECT_NE(OnnxPredictor::load(config, predictor).message().find("no model file"), std::string::npos);
  const std::string garbage = temp_file("garbage");
  {
    std::ofstream f(garbage);
    f << "not a protocol buffer";
  }
  config.model_path = garbage;
  EXPECT_NE(OnnxPredictor::load(config, predictor).message().find("does not load"), std::string::npos);
  std::remove(garbage.c_str());

  const std::string path = temp_file("mirror-names");
  ASSERT_TRUE(write_mirror_model(path, 2048));
  config.model_path = path;
  config.target = "tpu";
  EXPECT_NE(OnnxPredictor::load(config, predictor).message().find("target"), std::string::npos);
  config.target = "cpu";
  config.output = "no_such_output";
  config.image_input = "";
  config.camera_input = "";
  ASSERT_TRUE(OnnxPredictor::load(config, predictor).is_ok());
  PredictedSurface out;
  EXPECT_NE(predictor->predict(box_request(), out).message().find("inference failed"), std::string::npos);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace flyco::prediction
