// SPDX-License-Identifier: Apache-2.0
#include "onboard_params.hpp"

namespace flyco::onboard {

OnboardParams::OnboardParams() {
  log_block_.add_choice("level", log.level, "info", {"debug", "info", "warn", "error"},
                        "Lowest level of log record written; lower ones are discarded at the "
                        "caller, before formatting.");

  health_block_.add_double("report_period_s", health.report_period_s, 1.0, 0.1, 3600.0, "s",
                           "How often the health monitor logs a summary of every loop.");
  health_block_.add_int("overrun_warn_count", health.overrun_warn_count, 1, 1, 1'000'000,
                        "overruns", "New overruns of one loop within a report period that make "
                        "the health monitor log a warning.");

  sim_block_.add_choice("charge", sim.charge, "measured", {"measured", "fixed", "none"},
                        "Simulation only: how compute is charged to simulated time: measured host "
                        "time times compute_scale, a fixed cost per step (deterministic), or none.");
  sim_block_.add_double("compute_scale", sim.compute_scale, 1.0, 0.0, 100.0, "",
                        "Simulation only: simulated seconds charged per measured host second "
                        "(set to the Jetson's slowdown relative to the host).");
  sim_block_.add_int("fixed_charge_us", sim.fixed_charge_us, 100, 0, 1'000'000, "us",
                     "Simulation only: cost charged per step when charge = \"fixed\".");
  sim_block_.add_double("step_ms", sim.step_ms, 10.0, 0.1, 1000.0, "ms",
                        "Simulation only: simulated time the driver advances per step; signals "
                        "and progress are checked between steps.");
}

void OnboardParams::register_all(platform::ParamRegistry& registry) {
  registry.add(log_block_);
  registry.add(health_block_);
  registry.add(sim_block_);
}

}  // namespace flyco::onboard
