// SPDX-License-Identifier: Apache-2.0
#pragma once
// Plain value types shared by the device interfaces. The HAL stays free of Eigen so that a back
// end never drags a maths library into a driver; modules convert at their boundary.
#include <cmath>

namespace flyco::hal {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  bool finite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(z); }
};

// Hamilton quaternion, body FLU to world ENU.
struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
  bool finite() const {
    return std::isfinite(w) && std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
  }
};

// Heading (rad, counter-clockwise from east) of the body x axis of a body FLU -> world ENU
// rotation.
inline double yaw_of(const Quat& q) { return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z)); }

}  // namespace flyco::hal
