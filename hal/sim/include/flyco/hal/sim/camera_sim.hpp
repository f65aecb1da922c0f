// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated gimbal camera: a pinhole camera that ray-casts the World once per pixel and
// gives a shaded colour image (Lambert with a fixed sun, per-triangle material colour), and on
// request the object-id image and depth, all from the same rays.
#include <cstdint>
#include <vector>

#include "flyco/hal/camera.hpp"
#include "flyco/hal/sim/lidar_sim.hpp"
#include "flyco/hal/sim/world.hpp"

namespace flyco::hal::sim {

struct CameraSimConfig {
  int width = 640;
  int height = 360;
  double horizontal_fov_deg = 84.0;
  double max_range = 200.0;  // m
};

struct RenderRequest {
  bool colour = true;
  bool object_ids = false;
  bool depth = false;
};

struct RenderedImage {
  CameraIntrinsics intrinsics;
  std::vector<std::uint8_t> bgr;         // width*height*3
  std::vector<std::uint16_t> object_id;  // width*height, 0 = sky
  std::vector<float> depth;              // width*height, m along the optical axis, 0 = sky
};

class CameraSim {
 public:
  explicit CameraSim(CameraSimConfig config);
  CameraIntrinsics intrinsics() const { return intrinsics_; }

  // `pose`: camera optical frame (x right, y down, z forward) -> world. Buffers in `out` are
  // reused between calls.
  void render(const World& world, const SensorPose& pose, const RenderRequest& what, RenderedImage& out);

 private:
  CameraSimConfig config_;
  CameraIntrinsics intrinsics_;
  std::vector<Ray> rays_;
  std::vector<RayHit> hits_;
  std::vector<float> axis_cos_;  // per pixel: cos of the angle to the optical axis (for depth)
};

}  // namespace flyco::hal::sim
