// SPDX-License-Identifier: Apache-2.0
#pragma once
// Builds a PredictionRequest from what perception and mapping hold (paper, "Multi-modal Inputs
// and Preprocessing"): the target voxels, less small parts detached from the main body (not in
// the paper), farthest-point-sampled to N_i points; the segmented
// frame in which the largest fraction of those points projects inside the mask; its camera;
// the prompt text; then the Eq. 5 normalisation. The frame goes as its masked crop, resized so
// that its long side is `crop_side` px (the paper's DINO input is 18 x 18 patches of 14 px).
#include <functional>
#include <span>
#include <vector>

#include "flyco/perception/segmented_frame_buffer.hpp"
#include "flyco/platform/status.hpp"
#include "flyco/prediction/prediction_request.hpp"

namespace flyco::prediction {

struct RequestBuilderConfig {
  std::size_t sample_count = 2048;  // N_i
  // Farthest-point sampling costs points x N_i: a larger target map is first thinned to this
  // many by a fixed-seed random draw (a whole building's map is 100k voxels, 200M distances a
  // second at 1 Hz otherwise); FPS over 8 N_i uniform draws keeps its even spread.
  std::size_t fps_pool = 16384;
  // Target points in a part of the map detached from the main body (cells of part_link_m
  // touching) and under min_part_share of its largest part are left out: a tree or a wall
  // the segmentation once took for the target is a handful of voxels, but farthest-point
  // sampling picks every one of them, and the predicted volume then spans the gap to it.
  float part_link_m = 2.0F;
  double min_part_share = 0.05;
  int crop_side = 252;              // px, long side of the crop as sent
  double crop_margin = 0.08;        // of the mask's box, each side
  std::size_t max_observers = 16;   // LiDAR positions kept, farthest-point sampled
  std::size_t min_points = 32;      // fewer target points: nothing to predict from
  std::size_t silhouettes = 8;      // further frames whose masks go along (visual hull)
  int silhouette_side = 160;        // px, long side of those masks
  int free_cells = 64;              // free-space grid cells along the box's longest side
  float free_margin = 0.3F;         // normalised, free-space box beyond the target's
};

struct RequestInputs {
  std::span<const Eigen::Vector3f> target_points;          // world, the target map's voxels
  std::span<const perception::SegmentedFrame> frames;      // the shared buffer's snapshot
  std::span<const Eigen::Vector3f> observers;              // world, where the LiDAR saw from
  double ground_z = std::numeric_limits<double>::quiet_NaN();  // m, world; NaN when unknown
  const std::string* text = nullptr;
  // Whether the map has seen this world point empty; empty function: no free-space grid. A
  // cell counts as free when its centre and eight inner points all are.
  std::function<bool(const Eigen::Vector3d&)> is_free;
  std::uint64_t request_id = 0;
  std::int64_t t_sample_ns = 0;
};

struct RequestChoice {
  int frame_index = -1;       // into inputs.frames; -1 when no frame saw the target
  double mask_fraction = 0;   // of the sampled points that project inside its mask
  std::size_t stray_points = 0;  // of the sampling pool, left out as detached parts
};

class RequestBuilder {
 public:
  explicit RequestBuilder(RequestBuilderConfig config = {});
  // Fills `out`. Fails (out untouched) with fewer than min_points target points or a
  // non-finite point. Without a frame that sees the target the request goes without an image.
  platform::Status build(const RequestInputs& in, PredictionRequest& out, RequestChoice* choice = nullptr);

  const RequestBuilderConfig& config() const { return config_; }

 private:
  RequestBuilderConfig config_;
  std::vector<std::size_t> chosen_, pool_index_;
  std::vector<Eigen::Vector3f> pool_points_, main_points_;
  std::vector<std::uint32_t> main_index_;
  std::vector<float> scratch_;
  std::vector<Eigen::Vector3f> sampled_;
};

// The fraction of `points` (world) whose projection lands inside the frame's mask.
double mask_fraction(const perception::SegmentedFrame& frame, std::span<const Eigen::Vector3f> points);

}  // namespace flyco::prediction
