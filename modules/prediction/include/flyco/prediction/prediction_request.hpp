// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the onboard side sends the predictor (paper, "Multi-modal Inputs and Preprocessing"):
// the target's voxels as N_i = 2048 farthest-point-sampled points, the segmented frame that
// shows the most of them, its camera, and the user's text, all in the normalised frame of
// Eq. 5. Geometric cues the paper's network does not take ride along for the geometric
// predictor: the LiDAR positions the target was seen from, the space around the target the
// map has seen empty, the masks of a few more frames (a visual hull), and the ground height.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "flyco/hal/camera.hpp"
#include "flyco/prediction/normalisation.hpp"

namespace flyco::prediction {

// Limits the wire format enforces on both sides.
struct RequestLimits {
  static constexpr std::size_t kMaxPoints = 4096;
  static constexpr std::size_t kMaxObservers = 32;
  static constexpr std::size_t kMaxTextBytes = 512;
  static constexpr int kMaxImageSide = 512;  // px, the crop as sent
  static constexpr std::size_t kMaxSilhouettes = 8;
  static constexpr int kMaxSilhouetteSide = 256;  // px
  static constexpr int kMaxFreeCells = 96;        // per axis
};

struct RequestCamera {
  hal::CameraIntrinsics intrinsics;  // of the crop as sent (offset and resize applied)
  // Optical frame (x right, y down, z forward) -> normalised target frame.
  Eigen::Isometry3d local_from_camera = Eigen::Isometry3d::Identity();
};

// One more frame's mask with its camera, downscaled: it says where the target is not.
struct SilhouetteView {
  RequestCamera camera;  // of the downscaled mask
  cv::Mat1b mask;        // 255 = target
};

// Cells of a box around the target (normalised frame) that the occupancy map has seen empty.
struct FreeSpaceGrid {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();  // corner of cell (0, 0, 0)
  float cell = 0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<std::uint8_t> free;  // nx * ny * nz, x fastest; 1 = seen empty
  bool empty() const { return free.empty(); }
};

struct PredictionRequest {
  std::uint64_t request_id = 0;     // increases by one per request; responses echo it
  std::int64_t t_sample_ns = 0;     // stack clock: when the newest target voxel was taken
  Normalisation normalisation;
  std::string text;                 // the user's prompt, UTF-8
  std::vector<Eigen::Vector3f> points;     // normalised, within the unit ball
  std::vector<Eigen::Vector3f> observers;  // normalised LiDAR positions the target was seen from
  float ground_z = std::numeric_limits<float>::quiet_NaN();  // normalised; NaN when unknown
  RequestCamera camera;
  cv::Mat3b image;  // the masked crop (pixels outside the mask black), BGR
  cv::Mat1b mask;   // same size; 255 = target
  std::vector<SilhouetteView> silhouettes;  // other frames that see the target
  FreeSpaceGrid free_space;                 // empty when the map gave none
};

}  // namespace flyco::prediction
