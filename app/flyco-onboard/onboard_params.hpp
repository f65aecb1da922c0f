// SPDX-License-Identifier: Apache-2.0
#pragma once
// The parameters flyco-onboard itself owns (modules add their own blocks as they arrive).
// Every key is documented in flash/onboard.toml, the field configuration; a unit test keeps the
// two in step.
#include <cstdint>
#include <string>

#include "flyco/platform/params.hpp"

namespace flyco::onboard {

struct LogParams {
  std::string level;  // "debug" | "info" | "warn" | "error"
};

struct HealthParams {
  double report_period_s = 0;          // s
  std::int64_t overrun_warn_count = 0;  // overruns per report that raise a warning
};

struct SimParams {
  std::string charge;       // "measured" | "fixed" | "none"
  double compute_scale = 0;  // simulated s per measured host s
  std::int64_t fixed_charge_us = 0;
  double step_ms = 0;  // how far the driver advances simulated time per step
};

// Owns the values and the blocks that describe them.
class OnboardParams {
 public:
  OnboardParams();
  OnboardParams(const OnboardParams&) = delete;
  OnboardParams& operator=(const OnboardParams&) = delete;

  void register_all(platform::ParamRegistry& registry);

  LogParams log;
  HealthParams health;
  SimParams sim;

 private:
  platform::ParamBlock log_block_{"log"};
  platform::ParamBlock health_block_{"health"};
  platform::ParamBlock sim_block_{"sim"};
};

}  // namespace flyco::onboard
