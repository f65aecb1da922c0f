// SPDX-License-Identifier: Apache-2.0
// Wake-up jitter of a 1 kHz RateLoop on the monotonic clock: SCHED_FIFO against SCHED_OTHER,
// idle and with another process loading every core (one busy child process per CPU, at normal
// priority). Reports the median, 99th percentile and maximum lateness after the release.
// SCHED_FIFO rows need root (or CAP_SYS_NICE) and are skipped with a message otherwise.
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include "flyco/platform/rate_loop.hpp"
#include "flyco/platform/realtime.hpp"

namespace {

using namespace std::chrono_literals;
using flyco::platform::Nanos;

constexpr int kCycles = 2000;  // 2 s at 1 kHz
constexpr int kFifoPriority = 80;

// Busy child processes at SCHED_OTHER, one per online CPU, killed when this goes out of scope.
class CpuLoad {
 public:
  explicit CpuLoad(bool enabled) {
    if (!enabled) return;
    const int n = flyco::platform::online_cpus().highest() + 1;
    for (int i = 0; i < n; ++i) {
      const pid_t pid = fork();
      if (pid == 0) {
        volatile std::uint64_t x = 0;
        for (;;) x = x + 1;
      }
      if (pid > 0) children_.push_back(pid);
    }
    std::this_thread::sleep_for(100ms);  // let the load settle
  }
  ~CpuLoad() {
    for (pid_t pid : children_) kill(pid, SIGKILL);
    for (pid_t pid : children_) waitpid(pid, nullptr, 0);
  }

 private:
  std::vector<pid_t> children_;
};

double percentile(std::vector<std::int64_t>& v, double q) {
  const auto k = static_cast<std::size_t>(q * double(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return double(v[k]);
}

void BM_RateLoopJitter(benchmark::State& state) {
  const bool fifo = state.range(0) != 0;
  const bool loaded = state.range(1) != 0;
  std::vector<std::int64_t> lateness;
  lateness.reserve(kCycles);
  std::string error;
  for (auto _ : state) {
    lateness.clear();
    CpuLoad load(loaded);
    std::thread t([&] {
      if (fifo) {
        sched_param p{};
        p.sched_priority = kFifoPriority;
        if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) != 0) {
          error = "SCHED_FIFO not permitted (run as root)";
          return;
        }
      }
      flyco::platform::MonotonicClock clock;
      flyco::platform::RateLoop loop(clock, 1ms, 1ms);
      std::atomic<bool> stop{false};
      loop.run(
          [&](flyco::platform::LoopContext& ctx) {
            lateness.push_back((ctx.now() - ctx.release()).count());
            if (lateness.size() == kCycles) stop = true;
          },
          stop);
    });
    t.join();
    if (!error.empty()) {
      state.SkipWithError(error.c_str());
      return;
    }
  }
  state.counters["median_us"] = percentile(lateness, 0.5) / 1e3;
  state.counters["p99_us"] = percentile(lateness, 0.99) / 1e3;
  state.counters["max_us"] = double(*std::max_element(lateness.begin(), lateness.end())) / 1e3;
  state.SetLabel(std::string(fifo ? "SCHED_FIFO" : "SCHED_OTHER") + (loaded ? ", cores loaded" : ", idle"));
}
BENCHMARK(BM_RateLoopJitter)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"fifo", "load"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
