// SPDX-License-Identifier: Apache-2.0
#pragma once
// Segmentation through an exported model run by OpenCV's DNN module (ONNX). Two shapes of
// export are supported, named in the configuration with their tensor names:
//  - one stage: image -> mask logits; prompts then select the connected regions under the
//    positive points or mostly inside the box;
//  - a SAM-style pair: an image encoder, and a prompt decoder fed the encoder's outputs (under
//    the same names) plus point coordinates and labels (SAM's convention: 1 positive,
//    0 negative, 2 and 3 a box's corners, coordinates in the model's input pixels).
// Pre-processing: resize to the model's input size, BGR to RGB, (x - mean) / std per channel,
// NCHW float. Post-processing: logits resized back to the image, thresholded.
//
// Memory: SAM2's memory-attention network is not part of these exports yet, so without a
// visual prompt the back end prompts itself from the best keyframe (its mask's box and
// centroid) and writes no memory features; the cross-modal refiner's keyframe choice still
// decides which frame that is.
#include <array>
#include <memory>
#include <opencv2/dnn.hpp>
#include <string>
#include <vector>

#include "flyco/perception/segmenter.hpp"

namespace flyco::perception {

struct DnnSegmenterConfig {
  std::string model_path;    // one stage, or the pair's image encoder
  std::string decoder_path;  // empty: one stage
  std::string image_input = "image";
  std::vector<std::string> encoder_outputs{"image_embeddings"};  // pair only
  std::string points_input = "point_coords";                     // pair only, [1, N, 2]
  std::string labels_input = "point_labels";                     // pair only, [1, N]
  std::string mask_output = "mask_logits";                       // [1, K, h, w]; the first is used
  int input_width = 1024, input_height = 1024;
  std::array<double, 3> mean{123.675, 116.28, 103.53};  // RGB, 0..255 scale
  std::array<double, 3> std{58.395, 57.12, 57.375};
  float mask_threshold = 0.0F;  // on the logits
  std::string target = "cpu";   // "cpu", "cuda" or "cuda_fp16" (OpenCV built with CUDA, as on the Jetson)
};

// Why a configuration cannot be used, naming the field.
platform::Status validate(const DnnSegmenterConfig& config);

class DnnSegmenter final : public Segmenter {
 public:
  // Reads the model file(s); errors name the file and OpenCV's reason.
  static platform::Status load(const DnnSegmenterConfig& config, std::unique_ptr<DnnSegmenter>& out);

  platform::Status segment(const SegmentRequest& request, Segmentation& out) override;
  const char* name() const override { return "OpenCV DNN segmenter"; }

 private:
  explicit DnnSegmenter(DnnSegmenterConfig config) : config_(std::move(config)) {}
  platform::Status infer(const cv::Mat3b& image, const Prompt& prompt, cv::Mat1f& logits);
  // One stage: keep the regions the prompt points at.
  void select_regions(const Prompt& prompt, cv::Mat1b& mask) const;

  DnnSegmenterConfig config_;
  cv::dnn::Net encoder_, decoder_;
  cv::Mat blob_;
  cv::Mat1f logits_;
};

}  // namespace flyco::perception
