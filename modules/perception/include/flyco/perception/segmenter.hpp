// SPDX-License-Identifier: Apache-2.0
#pragma once
// The segmentation model behind an interface (paper: SAM2 with text through early fusion, EVF-
// SAM): an image, the prompts (text, boxes, points) and the chosen memory keyframes give a mask,
// a score and the back end's memory features for this frame. Back ends: SimSegmenter (the
// simulator's stand-in, from the object-id image) and DnnSegmenter (an exported model through
// OpenCV's DNN module).
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

#include "flyco/perception/camera_view.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::perception {

struct PointPrompt {
  cv::Point2f pixel;
  bool positive = true;
};

struct Prompt {
  std::string text;
  std::vector<cv::Rect2f> boxes;     // px
  std::vector<PointPrompt> points;   // px
  bool has_visual() const { return !boxes.empty() || !points.empty(); }
};

// One frame's result as the memory bank keeps it.
struct MemoryEntry {
  std::uint64_t frame = 0;
  cv::Mat1b mask;              // 0 / 255, the image's size
  cv::Rect box;                // the mask's bounding box; empty for an empty mask
  float score = 0;             // the model's confidence
  float s_kf = 0, s_geo = 0;   // keyframe scores (paper Eqs. 1-4), set by the refiner
  cv::Mat features;            // the back end's own memory for this frame
  CameraView view;
};

struct SegmentRequest {
  std::uint64_t frame = 0;
  cv::Mat3b image;                                   // BGR
  CameraView view;                                   // for back ends that want it (the simulator's)
  const Prompt* prompt = nullptr;                    // null: track from memory alone
  std::span<const MemoryEntry* const> keyframes;     // chosen from the memory bank
};

struct Segmentation {
  cv::Mat1b mask;     // 0 / 255, the image's size
  float score = 0;
  cv::Mat features;   // becomes MemoryEntry::features
};

class Segmenter {
 public:
  virtual ~Segmenter() = default;
  // Errors (wrong image size, a model that failed) leave `out` empty and say why.
  virtual platform::Status segment(const SegmentRequest& request, Segmentation& out) = 0;
  virtual const char* name() const = 0;
};

// Bounding box of the non-zero pixels; empty when there are none.
cv::Rect mask_box(const cv::Mat1b& mask);
double box_iou(const cv::Rect2d& a, const cv::Rect2d& b);
// IoU of two masks' non-zero pixels; 0 when both are empty.
double pixel_iou(const cv::Mat1b& a, const cv::Mat1b& b);

}  // namespace flyco::perception
