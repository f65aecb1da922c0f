// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <optional>
#include <string>

#include "flyco/platform/status.hpp"

namespace flyco::onboard {

struct CliOptions {
  bool help = false;
  bool print_topology = false;  // print the thread table and exit
  bool print_params = false;    // print every parameter and exit (after loading --config)
  bool no_realtime = false;     // run without SCHED_FIFO, affinity and mlockall (logged)
  bool fold_cpus = false;       // map the Orin NX CPU plan onto this host's CPUs (logged)
  std::optional<double> sim_seconds;  // run on the simulated lockstep clock for this long
  std::optional<double> run_seconds;  // on the real clock, stop after this long
  std::string config_path;            // parameter override file
};

platform::Status parse_cli(int argc, const char* const* argv, CliOptions& out);
const char* cli_usage();

}  // namespace flyco::onboard
