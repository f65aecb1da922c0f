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

}  // namespace flyco::hal
