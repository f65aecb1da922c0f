// SPDX-License-Identifier: Apache-2.0
#pragma once
// The slot for a learned surface predictor: an ONNX file run by OpenCV's DNN module, with the
// paper's contract ("Multi-modal Inputs and Preprocessing", Implementation Details):
//   points  [1, N_i, 3]   P_tar, normalised (Eq. 5), N_i = 2048 (fewer are repeated cyclically)
//   image   [1, 3, S, S]  I_tar, the masked crop letterboxed to S = 252 px (18 x 18 patches of
//                         14 px for DINO), RGB scaled to 0..1, black outside the mask
//   camera  [1, 16]       g_tar: fx, fy, cx, cy of that S x S image divided by S, then R
//                         (row-major, camera to normalised target frame) and t (normalised)
//   output  [1, N_o, 3]   P_comp, normalised
// An input whose name is configured empty is not fed (a model without an image branch). The
// text prompt is not fed: the paper encodes it with SigLIP's text tower, which needs its
// tokenizer; a model that takes text embeddings adds that input with the model.
// The completed points then become dense points and a closed mesh (point_surface.hpp).
#include <memory>
#include <opencv2/dnn.hpp>
#include <string>

#include "flyco/prediction/point_surface.hpp"
#include "flyco/prediction/predictor.hpp"

namespace flyco::prediction {

struct OnnxPredictorConfig {
  std::string model_path;
  std::string points_input = "points";
  std::string image_input = "image";
  std::string camera_input = "camera";
  std::string output = "completion";
  int input_points = 2048;  // N_i
  int image_side = 252;     // S
  double rho_min = 0.5;     // m, densification spacing
  std::string target = "cpu";  // "cpu", "cuda" or "cuda_fp16" (OpenCV built with CUDA)
};

class OnnxPredictor final : public Predictor {
 public:
  // Reads the model; errors name the file and OpenCV's reason, or the configuration field.
  static platform::Status load(const OnnxPredictorConfig& config, std::unique_ptr<OnnxPredictor>& out);
  std::string name() const override { return "onnx:" + config_.model_path; }
  platform::Status predict(const PredictionRequest& request, PredictedSurface& out) override;

 private:
  OnnxPredictor(OnnxPredictorConfig config, cv::dnn::Net net) : config_(std::move(config)), net_(std::move(net)) {}
  OnnxPredictorConfig config_;
  cv::dnn::Net net_;
};

}  // namespace flyco::prediction
