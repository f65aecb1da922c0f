// SPDX-License-Identifier: Apache-2.0
#pragma once
// Linear extended state observer for one position axis of a velocity-commanded aircraft (Han's
// ADRC, in Gao's bandwidth parameterisation). The plant is taken as p' = u + f: the commanded
// velocity u plus everything else lumped into f (the flight controller's lag, wind pushing the
// airframe, a miscalibrated velocity loop). The observer tracks z1 ~ p and z2 ~ f from the
// measured position alone:
//   z1' = z2 + u + 2 w (p - z1),   z2' = w^2 (p - z1)
// so both observer poles sit at -w. The controller subtracts z2 from its command, cancelling
// the disturbance at the observer's bandwidth instead of waiting for an integrator to wind up.
namespace flyco::control {

class LinearEso {
 public:
  explicit LinearEso(double bandwidth = 4.0) : bandwidth_(bandwidth) {}

  void reset(double position) {
    z1_ = position;
    z2_ = 0;
  }
  // One step of dt with the measured position and the command that was applied over that step
  // (semi-implicit Euler: the disturbance estimate first, then the position estimate with it).
  void update(double measured, double applied_command, double dt);

  double position() const { return z1_; }
  double disturbance() const { return z2_; }

 private:
  double bandwidth_;
  double z1_ = 0, z2_ = 0;
};

}  // namespace flyco::control
