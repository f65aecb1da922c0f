// SPDX-License-Identifier: Apache-2.0
#pragma once
// PID on one position axis, producing a velocity correction (m/s). The derivative acts on the
// velocity error (reference minus measured velocity), which the flight controller measures
// directly, so no differentiation of a noisy position is needed. Anti-windup: the integral is
// clamped, and it does not grow while the command is saturated in the direction the error
// pushes (conditional integration). The caller asks for the output first, saturates the whole
// command, then integrates with what the saturation did, so not even one step winds up.
namespace flyco::control {

struct PidGains {
  double kp = 1.2;            // 1/s
  double ki = 0.3;            // 1/s^2
  double kd = 0.1;            // unitless (velocity error to velocity command)
  double max_integral = 0.5;  // m/s, the integral's largest contribution
};

class PidAxis {
 public:
  explicit PidAxis(PidGains gains = {}) : gains_(gains) {}

  void reset() { integral_ = 0; }
  double output(double position_error, double velocity_error) const;
  // `saturated_sign`: +1 / -1 when this step's command was clipped at its upper / lower side, 0
  // when it was not.
  void integrate(double position_error, double dt, int saturated_sign);
  double integral_term() const { return gains_.ki * integral_; }

 private:
  PidGains gains_;
  double integral_ = 0;  // m s
};

}  // namespace flyco::control
