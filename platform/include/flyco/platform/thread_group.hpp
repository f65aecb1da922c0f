// SPDX-License-Identifier: Apache-2.0
#pragma once
// Starts the threads of a static thread table together. Each thread applies its own name,
// policy, priority and affinity, reads them back, and waits at a common barrier; only when every
// thread reports success do all of them start their bodies. If any fails (and real-time was not
// explicitly disabled) none starts, and start() returns the reasons.
#include <pthread.h>

#include <atomic>
#include <barrier>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flyco/platform/realtime.hpp"
#include "flyco/platform/sim_clock.hpp"
#include "flyco/platform/status.hpp"
#include "flyco/platform/thread_spec.hpp"

namespace flyco::platform {

struct ThreadGroupOptions {
  // false only with the app's explicit --no-realtime: threads keep SCHED_OTHER and any CPU.
  bool realtime = true;
  // Map CPU sets written for the Orin NX onto this host's CPUs (see fold_cpus()).
  bool fold_cpus = false;
  // In simulation, periodic threads become participants of this lockstep clock before the
  // barrier, so time cannot move before every loop is ready.
  SimClock* lockstep = nullptr;
};

// The body of a thread: runs until `stop` is set (or its clock shuts down).
using ThreadBody = std::function<void(const std::atomic<bool>& stop)>;

struct StartedThread {
  ThreadSpec spec;
  CpuSet requested_cpus;  // after folding
  AppliedScheduling applied;  // read back from the kernel inside the thread
};

class ThreadGroup {
 public:
  explicit ThreadGroup(ThreadGroupOptions options) : options_(options) {}
  ~ThreadGroup();
  ThreadGroup(const ThreadGroup&) = delete;
  ThreadGroup& operator=(const ThreadGroup&) = delete;

  // Before start() only.
  void add(const ThreadSpec& spec, ThreadBody body);

  // Creates every thread and waits until each has applied and checked its scheduling. On
  // success all bodies are running; on failure every thread has exited again.
  Status start();

  // Sets the stop flag that every body watches; join() waits for them.
  void request_stop() noexcept { stop_.store(true, std::memory_order_release); }
  void join();

  const std::vector<StartedThread>& threads() const { return started_; }
  const ThreadGroupOptions& options() const { return options_; }

 private:
  struct Entry {
    ThreadSpec spec;
    ThreadBody body;
    pthread_t handle{};
    bool created = false;
    std::string error;  // written by the thread before the barrier, read by start() after it
    ThreadGroup* group = nullptr;
    std::size_t index = 0;
  };
  static void* thread_main(void* arg);
  void run_entry(Entry& e);

  ThreadGroupOptions options_;
  std::vector<std::unique_ptr<Entry>> entries_;
  std::vector<StartedThread> started_;
  std::unique_ptr<std::barrier<>> barrier_;
  std::atomic<bool> go_{false};
  std::atomic<bool> stop_{false};
};

}  // namespace flyco::platform
