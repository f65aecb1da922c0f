// SPDX-License-Identifier: Apache-2.0
#pragma once
// The composition root of flyco-onboard: builds the runtime in named boot phases and tears it
// down in the mirrored order (F Prime's topology set-up is the model):
//
//   construct        clock, logger, parameter blocks, loops, thread group
//   connect          HAL devices (none are composed yet)
//   configure        memory locking and the real-time policy
//   load parameters  compiled-in defaults, then the override file, validated all or nothing
//   start            every thread behind one barrier, scheduling read back
//
// and on the way down: stop, (parameters need no unloading), unconfigure, disconnect, destruct.
// Until later issues add modules the runtime runs its health monitor only.
#include <memory>
#include <optional>

#include "cli.hpp"
#include "flyco/platform/clock.hpp"
#include "flyco/platform/log.hpp"
#include "flyco/platform/params.hpp"
#include "flyco/platform/rate_loop.hpp"
#include "flyco/platform/sim_clock.hpp"
#include "flyco/platform/thread_group.hpp"
#include "health_monitor.hpp"
#include "onboard_params.hpp"

namespace flyco::onboard {

class OnboardApp {
 public:
  explicit OnboardApp(CliOptions cli);
  ~OnboardApp();

  // Boots, runs until a signal (SIGINT/SIGTERM, which the caller must have blocked in every
  // thread), the --duration or the --sim horizon, and tears down. Returns the process exit code.
  int run();

 private:
  struct Phase {
    const char* name;
    platform::Status (*up)(OnboardApp&);
    void (*down)(OnboardApp&);
  };

  platform::Status construct();
  platform::Status connect();
  platform::Status configure();
  platform::Status load_parameters();
  platform::Status start();
  void stop();
  void unload_parameters() {}
  void unconfigure();
  void disconnect() {}
  void destruct();

  void run_until_end();

  CliOptions cli_;
  std::unique_ptr<platform::Clock> clock_;
  platform::SimClock* sim_clock_ = nullptr;  // == clock_ in simulation
  std::unique_ptr<platform::Logger> logger_;
  OnboardParams params_;
  platform::ParamRegistry registry_;
  std::unique_ptr<platform::RateLoop> health_loop_;
  std::unique_ptr<HealthMonitor> health_;
  std::unique_ptr<platform::ThreadGroup> threads_;
  bool memory_locked_ = false;
  bool started_ = false;
};

}  // namespace flyco::onboard
