// SPDX-License-Identifier: Apache-2.0
#include "onboard_app.hpp"

#include <csignal>
#include <cstdio>

#include "flyco/platform/param_file.hpp"
#include "flyco/platform/realtime.hpp"
#include "thread_table.hpp"
#include "topology.hpp"

namespace flyco::onboard {
namespace {

constexpr std::chrono::milliseconds kLogDrainInterval{20};

platform::ComputeCharge charge_mode(const std::string& name) {
  if (name == "fixed") return platform::ComputeCharge::kFixed;
  if (name == "none") return platform::ComputeCharge::kNone;
  return platform::ComputeCharge::kMeasured;
}

// A pending SIGINT/SIGTERM, without waiting longer than `timeout`.
bool stop_signal_pending(std::chrono::nanoseconds timeout) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout.count() / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(timeout.count() % 1'000'000'000);
  const int sig = sigtimedwait(&set, nullptr, &ts);
  if (sig == SIGINT || sig == SIGTERM) {
    FLYCO_LOG_INFO("onboard", "received %s, stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
    return true;
  }
  return false;
}

}  // namespace

OnboardApp::OnboardApp(CliOptions cli) : cli_(std::move(cli)) {}
OnboardApp::~OnboardApp() = default;

platform::Status OnboardApp::construct() {
  if (cli_.sim_seconds) {
    auto sim = std::make_unique<platform::SimClock>();
    sim_clock_ = sim.get();
    clock_ = std::move(sim);
  } else {
    clock_ = std::make_unique<platform::MonotonicClock>();
  }
  logger_ = std::make_unique<platform::Logger>(*clock_);
  platform::install_logger(logger_.get());
  params_.register_all(registry_);

  const ThreadSpec& health_spec = kThreadTable[kHealthThread];
  health_loop_ = std::make_unique<platform::RateLoop>(*clock_, health_spec.period, health_spec.budget);
  health_ = std::make_unique<HealthMonitor>(params_.health, *logger_);
  health_->watch(health_spec.name, *health_loop_);

  platform::ThreadGroupOptions options;
  options.realtime = !cli_.no_realtime;
  options.fold_cpus = cli_.fold_cpus;
  options.lockstep = sim_clock_;
  threads_ = std::make_unique<platform::ThreadGroup>(options);
  threads_->add(health_spec, [this](const std::atomic<bool>& stop) {
    health_loop_->run([this](platform::LoopContext& ctx) { health_->step(ctx.now()); }, stop);
  });
  threads_->add(kThreadTable[kLogWriterThread], [this](const std::atomic<bool>& stop) {
    platform::run_log_writer(*logger_, stop, stderr, kLogDrainInterval);
  });
  return platform::Status::ok();
}

platform::Status OnboardApp::connect() {
  FLYCO_LOG_INFO("onboard", "connect: no HAL devices are composed into this build yet");
  return platform::Status::ok();
}

platform::Status OnboardApp::configure() {
  if (cli_.no_realtime) {
    FLYCO_LOG_WARN("onboard", "real-time scheduling DISABLED by --no-realtime: no SCHED_FIFO, "
                   "no CPU affinity, no mlockall");
    return platform::Status::ok();
  }
  if (cli_.fold_cpus) {
    FLYCO_LOG_WARN("onboard", "--fold-cpus: the Orin NX CPU plan is folded onto this host's "
                   "CPUs {%s}", platform::describe(platform::online_cpus()).c_str());
  }
  if (auto s = platform::lock_memory(); !s) return s;
  memory_locked_ = true;
  return platform::Status::ok();
}

void OnboardApp::unconfigure() {
  if (memory_locked_) platform::unlock_memory();
  memory_locked_ = false;
}

platform::Status OnboardApp::load_parameters() {
  if (!cli_.config_path.empty()) {
    if (auto s = platform::load_param_file(cli_.config_path, registry_); !s) return s;
    FLYCO_LOG_INFO("onboard", "parameters: defaults overridden by %s", cli_.config_path.c_str());
  } else {
    FLYCO_LOG_INFO("onboard", "parameters: compiled-in defaults (no --config)");
  }
  platform::LogLevel level = platform::LogLevel::kInfo;
  platform::parse_log_level(params_.log.level, level);  // the parameter's choices guarantee it
  logger_->set_level(level);
  if (sim_clock_ != nullptr) {
    sim_clock_->set_compute_charge(charge_mode(params_.sim.charge), params_.sim.compute_scale,
                                   std::chrono::microseconds(params_.sim.fixed_charge_us));
  }
  return platform::Status::ok();
}

platform::Status OnboardApp::start() {
  if (auto s = threads_->start(); !s) return s;
  started_ = true;
  print_applied(threads_->threads(), !cli_.no_realtime, stdout);
  std::fflush(stdout);
  return platform::Status::ok();
}

void OnboardApp::stop() {
  if (!started_) return;
  threads_->request_stop();
  clock_->shutdown();
  threads_->join();
  started_ = false;
  // The writer thread has exited, so this thread may drain: the log then reads in order with
  // the report below.
  logger_->drain(stderr);
  const NamedLoop loops[] = {{kThreadTable[kHealthThread].name, health_loop_.get()}};
  print_loop_stats(loops, stdout);
  std::fflush(stdout);
}

void OnboardApp::destruct() {
  platform::install_logger(nullptr);
  if (logger_) logger_->drain(stderr);
  threads_.reset();
  health_.reset();
  health_loop_.reset();
  logger_.reset();
  clock_.reset();
  sim_clock_ = nullptr;
}

void OnboardApp::run_until_end() {
  if (sim_clock_ != nullptr) {
    // The main thread drives simulated time; loops run in lockstep between steps.
    const auto end = std::chrono::duration_cast<platform::Nanos>(
        std::chrono::duration<double>(*cli_.sim_seconds));
    const auto step = std::chrono::duration_cast<platform::Nanos>(
        std::chrono::duration<double, std::milli>(params_.sim.step_ms));
    const platform::Nanos wall_start = platform::cpu_stopwatch_now();
    platform::Nanos t = sim_clock_->now();
    while (t < end && !stop_signal_pending(platform::Nanos{0})) {
      t = std::min(t + step, end);
      sim_clock_->advance_to(t);
    }
    const double wall_s = double((platform::cpu_stopwatch_now() - wall_start).count()) / 1e9;
    const double sim_s = double(sim_clock_->now().count()) / 1e9;
    FLYCO_LOG_INFO("onboard", "simulated %.3f s in %.3f s of wall time (%.0fx real time)", sim_s,
                   wall_s, wall_s > 0 ? sim_s / wall_s : 0.0);
    return;
  }
  const platform::Nanos start = clock_->now();
  for (;;) {
    if (stop_signal_pending(std::chrono::milliseconds(100))) return;
    if (cli_.run_seconds &&
        clock_->now() - start >= std::chrono::duration<double>(*cli_.run_seconds)) {
      FLYCO_LOG_INFO("onboard", "--duration reached, stopping");
      return;
    }
  }
}

int OnboardApp::run() {
  static constexpr Phase kPhases[] = {
      {"construct", [](OnboardApp& a) { return a.construct(); }, [](OnboardApp& a) { a.destruct(); }},
      {"connect", [](OnboardApp& a) { return a.connect(); }, [](OnboardApp& a) { a.disconnect(); }},
      {"configure", [](OnboardApp& a) { return a.configure(); }, [](OnboardApp& a) { a.unconfigure(); }},
      {"load parameters", [](OnboardApp& a) { return a.load_parameters(); },
       [](OnboardApp& a) { a.unload_parameters(); }},
      {"start", [](OnboardApp& a) { return a.start(); }, [](OnboardApp& a) { a.stop(); }},
  };
  constexpr std::size_t kCount = std::size(kPhases);
  std::size_t reached = 0;
  int exit_code = 0;
  for (; reached < kCount; ++reached) {
    FLYCO_LOG_INFO("onboard", "boot: %s", kPhases[reached].name);
    if (auto s = kPhases[reached].up(*this); !s) {
      FLYCO_LOG_ERROR("onboard", "boot failed in phase '%s':", kPhases[reached].name);
      // Multi-line reasons (every bad parameter, every thread) go out whole, one per line.
      std::string msg = s.message();
      std::size_t pos = 0;
      while (pos <= msg.size()) {
        const std::size_t nl = msg.find('\n', pos);
        const std::string line = msg.substr(pos, nl == std::string::npos ? nl : nl - pos);
        FLYCO_LOG_ERROR("onboard", "  %s", line.c_str());
        if (nl == std::string::npos) break;
        pos = nl + 1;
      }
      exit_code = 1;
      break;
    }
  }
  if (reached == kCount) run_until_end();
  while (reached > 0) {
    --reached;
    FLYCO_LOG_INFO("onboard", "teardown: %s", kPhases[reached].name);
    if (reached == 0) FLYCO_LOG_INFO("onboard", "stopped cleanly");
    kPhases[reached].down(*this);
  }
  return exit_code;
}

}  // namespace flyco::onboard
