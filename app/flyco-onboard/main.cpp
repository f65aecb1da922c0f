// SPDX-License-Identifier: Apache-2.0
// flyco-onboard: the onboard runtime for the drone computer (and, with --sim, for simulation).
#include <csignal>
#include <cstdio>

#include "cli.hpp"
#include "flyco/platform/params.hpp"
#include "flyco/platform/param_file.hpp"
#include "onboard_app.hpp"
#include "onboard_params.hpp"
#include "thread_table.hpp"
#include "topology.hpp"

int main(int argc, char** argv) {
  using namespace flyco;
  onboard::CliOptions cli;
  if (auto s = onboard::parse_cli(argc, argv, cli); !s) {
    std::fprintf(stderr, "flyco-onboard: %s\n%s", s.message().c_str(), onboard::cli_usage());
    return 2;
  }
  if (cli.help) {
    std::fputs(onboard::cli_usage(), stdout);
    return 0;
  }
  if (cli.print_topology) {
    onboard::print_thread_table(onboard::kThreadTable, stdout);
    return 0;
  }
  if (cli.print_params) {
    onboard::OnboardParams params;
    platform::ParamRegistry registry;
    params.register_all(registry);
    if (!cli.config_path.empty()) {
      if (auto s = platform::load_param_file(cli.config_path, registry); !s) {
        std::fprintf(stderr, "flyco-onboard: %s\n", s.message().c_str());
        return 2;
      }
    }
    std::fputs(registry.describe().c_str(), stdout);
    return 0;
  }

  // SIGINT and SIGTERM are taken synchronously by the main thread (sigtimedwait); blocking them
  // here, before any thread exists, keeps them away from the real-time threads.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  onboard::OnboardApp app(std::move(cli));
  return app.run();
}
