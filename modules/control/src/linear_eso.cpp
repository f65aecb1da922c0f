// SPDX-License-Identifier: Apache-2.0
#include "flyco/control/linear_eso.hpp"

namespace flyco::control {

void LinearEso::update(double measured, double applied_command, double dt) {
  const double error = measured - z1_;
  z2_ += dt * bandwidth_ * bandwidth_ * error;
  z1_ += dt * (z2_ + applied_command + 2 * bandwidth_ * error);
}

}  // namespace flyco::control
