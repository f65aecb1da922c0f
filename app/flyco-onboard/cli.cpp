// SPDX-License-Identifier: Apache-2.0
#include "cli.hpp"

#include <cmath>
#include <cstdlib>
#include <string_view>

namespace flyco::onboard {
namespace {

platform::Status parse_seconds(std::string_view flag, const char* text, std::optional<double>& out) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v <= 0.0 || v > 1e6) {
    return platform::Status::error(std::string(flag) + ": expected a positive number of seconds, got '" +
                                   text + "'");
  }
  out = v;
  return platform::Status::ok();
}

}  // namespace

const char* cli_usage() {
  return "usage: flyco-onboard [options]\n"
         "  --config FILE       parameter override file (TOML; see flash/onboard.toml)\n"
         "  --sim SECONDS       run on the simulated lockstep clock for SECONDS of simulated time\n"
         "  --duration SECONDS  on the real clock, stop after SECONDS (default: until SIGINT/SIGTERM)\n"
         "  --no-realtime       do not apply SCHED_FIFO, CPU affinity or mlockall (logged)\n"
         "  --fold-cpus         map the Orin NX CPU plan onto this host's CPUs (CPU i -> i mod n)\n"
         "  --print-topology    print the thread table and exit\n"
         "  --print-params      print every parameter (after --config) and exit\n"
         "  --help              this text\n";
}

platform::Status parse_cli(int argc, const char* const* argv, CliOptions& out) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&](const char*& v) {
      if (i + 1 >= argc) return platform::Status::error(std::string(arg) + ": missing value");
      v = argv[++i];
      return platform::Status::ok();
    };
    const char* v = nullptr;
    if (arg == "--help" || arg == "-h") {
      out.help = true;
    } else if (arg == "--print-topology") {
      out.print_topology = true;
    } else if (arg == "--print-params") {
      out.print_params = true;
    } else if (arg == "--no-realtime") {
      out.no_realtime = true;
    } else if (arg == "--fold-cpus") {
      out.fold_cpus = true;
    } else if (arg == "--config") {
      if (auto s = value(v); !s) return s;
      out.config_path = v;
    } else if (arg == "--sim") {
      if (auto s = value(v); !s) return s;
      if (auto s = parse_seconds(arg, v, out.sim_seconds); !s) return s;
    } else if (arg == "--duration") {
      if (auto s = value(v); !s) return s;
      if (auto s = parse_seconds(arg, v, out.run_seconds); !s) return s;
    } else {
      return platform::Status::error("unknown option '" + std::string(arg) + "'");
    }
  }
  if (out.sim_seconds && out.run_seconds)
    return platform::Status::error("--sim and --duration exclude each other");
  return platform::Status::ok();
}

}  // namespace flyco::onboard
