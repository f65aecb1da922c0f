// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <cstdint>
#include <vector>

#include "flyco/platform/clock.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::hal {

struct CameraIntrinsics {
  int width = 0, height = 0;   // px
  double fx = 0, fy = 0;       // px
  double cx = 0, cy = 0;       // px
};

// A colour frame. Pixels are owned by the frame; back ends reuse frames from a pool so that a
// running camera does not allocate.
struct CameraFrame {
  platform::Nanos t_sample{0};  // exposure time stamp (stack clock), stamped at capture
  std::uint64_t sequence = 0;
  CameraIntrinsics intrinsics;
  std::vector<std::uint8_t> bgr;  // width * height * 3, row-major
};

class Camera {
 public:
  virtual ~Camera() = default;
  // Boot thread; may block while the device opens (back-end timeout).
  virtual platform::Status open() = 0;
  virtual void close() = 0;
  // Perception thread: waits up to `timeout` for the next frame and swaps it into `frame`
  // (the previous buffer goes back to the pool). False on timeout or a dead device.
  virtual bool grab(CameraFrame& frame, platform::Nanos timeout) = 0;
  virtual CameraIntrinsics intrinsics() const = 0;
};

}  // namespace flyco::hal
