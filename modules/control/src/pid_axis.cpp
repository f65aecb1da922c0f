// SPDX-License-Identifier: Apache-2.0
#include "flyco/control/pid_axis.hpp"

#include <algorithm>

namespace flyco::control {

double PidAxis::output(double position_error, double velocity_error) const {
  return gains_.kp * position_error + gains_.ki * integral_ + gains_.kd * velocity_error;
}

void PidAxis::integrate(double position_error, double dt, int saturated_sign) {
  const bool winding_up = (saturated_sign > 0 && position_error > 0) || (saturated_sign < 0 && position_error < 0);
  if (winding_up || gains_.ki <= 0) return;
  const double limit = gains_.max_integral / gains_.ki;
  integral_ = std::clamp(integral_ + position_error * dt, -limit, limit);
}

}  // namespace flyco::control
