// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/onnx_predictor.hpp"

#include <filesystem>
#include <opencv2/imgproc.hpp>

namespace flyco::prediction {

using platform::Status;

Status OnnxPredictor::load(const OnnxPredictorConfig& config, std::unique_ptr<OnnxPredictor>& out) {
  if (config.points_input.empty()) return Status::error("onnx predictor: points_input must be named (P_tar is required)");
  if (config.output.empty()) return Status::error("onnx predictor: output must be named");
  if (config.input_points < 16 || config.input_points > int(RequestLimits::kMaxPoints)) {
    return Status::error("onnx predictor: input_points must lie in 16..4096");
  }
  if (config.image_side < 16 || config.image_side > 1024) return Status::error("onnx predictor: image_side must lie in 16..1024");
  if (!std::filesystem::exists(config.model_path)) return Status::error("onnx predictor: no model file '" + config.model_path + "'");
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(config.model_path);
  } catch (const cv::Exception& e) {
    return Status::error("onnx predictor: '" + config.model_path + "' does not load: " + e.what());
  }
  if (net.empty()) return Status::error("onnx predictor: '" + config.model_path + "' holds no network");
  if (config.target == "cuda" || config.target == "cuda_fp16") {
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_CUDA);
    net.setPreferableTarget(config.target == "cuda" ? cv::dnn::DNN_TARGET_CUDA : cv::dnn::DNN_TARGET_CUDA_FP16);
  } else if (config.target != "cpu") {
    return Status::error("onnx predictor: target '" + config.target + "' is not cpu, cuda or cuda_fp16");
  }
  out.reset(new OnnxPredictor(config, std::move(net)));
  return Status::ok();
}

Status OnnxPredictor::predict(const PredictionRequest& r, PredictedSurface& out) {
  if (r.points.empty()) return Status::error("onnx predictor: the request has no points");
  const int n = config_.input_points, side = config_.image_side;
  const int point_dims[3] = {1, n, 3};
  cv::Mat points(3, point_dims, CV_32F);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = r.points[std::size_t(i) % r.points.size()];
    for (int a = 0; a < 3; ++a) points.ptr<float>(0, i)[a] = p[a];
  }
  // The crop letterboxed into S x S (scaled to fit, centred, black around), and the camera of
  // that image.
  const int image_dims[4] = {1, 3, side, side};
  cv::Mat image(4, image_dims, CV_32F, cv::Scalar(0));
  double scale = 1, offset_x = 0, offset_y = 0;
  if (!r.image.empty()) {
    scale = double(side) / std::max(r.image.cols, r.image.rows);
    const cv::Size size(std::max(1, int(r.image.cols * scale)), std::max(1, int(r.image.rows * scale)));
    offset_x = (side - size.width) / 2.0;
    offset_y = (side - size.height) / 2.0;
    cv::Mat3b resized;
    cv::resize(r.image, resized, size, 0, 0, cv::INTER_AREA);
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const cv::Vec3b bgr = resized(y, x);
        for (int c = 0; c < 3; ++c) image.ptr<float>(0, c, y + int(offset_y))[x + int(offset_x)] = float(bgr[2 - c]) / 255.0F;
      }
    }
  }
  cv::Mat camera(1, 16, CV_32F, cv::Scalar(0));
  const auto& k = r.camera.intrinsics;
  const Eigen::Matrix3d rot = r.camera.local_from_camera.rotation();
  const Eigen::Vector3d t = r.camera.local_from_camera.translation();
  const double values[16] = {k.fx * scale / side,
                             k.fy * scale / side,
                             (k.cx * scale + offset_x) / side,
                             (k.cy * scale + offset_y) / side,
                             rot(0, 0), rot(0, 1), rot(0, 2), rot(1, 0), rot(1, 1), rot(1, 2), rot(2, 0), rot(2, 1), rot(2, 2),
                             t.x(), t.y(), t.z()};
  for (int i = 0; i < 16; ++i) camera.at<float>(0, i) = float(values[i]);
  cv::Mat result;
  try {
    net_.setInput(points, config_.points_input);
    if (!config_.image_input.empty()) net_.setInput(image, config_.image_input);
    if (!config_.camera_input.empty()) net_.setInput(camera, config_.camera_input);
    result = net_.forward(config_.output);
  } catch (const cv::Exception& e) {
    return Status::error(std::string("onnx predictor: inference failed: ") + e.what());
  }
  // [1, N_o, 3] (or [N_o, 3]).
  if (result.total() % 3 != 0 || result.total() == 0 || result.depth() != CV_32F) {
    return Status::error("onnx predictor: output '" + config_.output + "' is not N_o x 3 floats");
  }
  const auto* v = result.ptr<float>();
  std::vector<Eigen::Vector3f> completion;
  for (std::size_t i = 0; i + 2 < result.total(); i += 3) {
    const Eigen::Vector3f p(v[i], v[i + 1], v[i + 2]);
    if (!p.allFinite()) return Status::error("onnx predictor: the model output a non-finite point");
    completion.push_back(p.cwiseMax(Eigen::Vector3f::Constant(-3.9F)).cwiseMin(Eigen::Vector3f::Constant(3.9F)));
  }
  return surface_from_points(completion, float(config_.rho_min / r.normalisation.scale), r.ground_z, {}, out);
}

}  // namespace flyco::prediction
