// SPDX-License-Identifier: Apache-2.0
#pragma once
// Simulated lockstep clock (DESIGN.md section 3; PX4's lockstep SITL is the model).
//
// Threads that sleep on this clock attach as participants. Simulated time stands still while
// any participant runs and moves only when all of them are asleep: it then jumps to the
// earliest deadline and releases exactly that one participant (ties: higher priority first,
// then the order of attaching). Participants therefore never run at the same time, and a run
// that charges fixed compute costs is identical every time, however loaded the host is.
// A simulator (or the app's main thread) drives time with advance_to(); time never passes the
// horizon it sets.
//
// Rule for participants: block only on this clock. A participant that waits on anything else
// (a mutex, a condition variable, I/O) while another participant holds what it needs stops the
// simulation; talk through the lock-free channels instead.
//
// This clock locks a mutex on every sleep; that is fine in simulation, and it is never used on
// the drone.
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "flyco/platform/clock.hpp"

namespace flyco::platform {

enum class ComputeCharge : std::uint8_t {
  kMeasured,  // measured host compute times `scale`: realistic, not bit-for-bit repeatable
  kFixed,     // a fixed cost per charge: deterministic runs (tests, benchmarks)
  kNone,      // compute takes no simulated time
};

struct SimClockConfig {
  Nanos start{0};
  ComputeCharge charge = ComputeCharge::kMeasured;
  double compute_scale = 1.0;  // simulated ns per measured host ns (e.g. Orin / host speed)
  Nanos fixed_charge{0};       // used when charge == kFixed
};

class SimClock final : public Clock {
 public:
  explicit SimClock(SimClockConfig config = {});
  ~SimClock() override;
  SimClock(const SimClock&) = delete;
  SimClock& operator=(const SimClock&) = delete;

  // Changes how compute is charged; only before any participant attaches (boot).
  void set_compute_charge(ComputeCharge charge, double compute_scale, Nanos fixed_charge);

  // Makes the calling thread a participant. Call before the driver first advances time (the
  // thread start barrier guarantees that for the app's threads). Participants due at the same
  // time run by priority, then by `order`; without one, the order of attaching counts, which
  // is only repeatable when threads attach one after another.
  void attach(std::string name, int priority);
  void attach(std::string name, int priority, std::uint64_t order);
  // Removes the calling thread; time may move on without it.
  void detach();

  // Driver side: runs every participant whose deadline is <= t, in lockstep order, and returns
  // with now() == t once all of them are asleep past t. Must not be called by a participant.
  void advance_to(Nanos t);

  Nanos now() const noexcept override;
  bool sleep_until(Nanos deadline) noexcept override;
  bool charge_compute(Nanos measured) noexcept override;
  bool is_simulated() const noexcept override { return true; }
  void shutdown() noexcept override;

  // Participants currently attached (for tests and diagnostics).
  std::size_t participant_count() const;

 private:
  enum class State : std::uint8_t { kRunning, kSleeping, kReleased };
  struct Participant {
    std::thread::id thread;
    std::string name;
    int priority = 0;
    std::uint64_t order = 0;
    State state = State::kRunning;
    Nanos deadline{0};
  };

  Participant* find_caller();            // requires mutex_
  bool any_runnable() const;             // requires mutex_
  void dispatch();                       // requires mutex_
  Nanos charge_for(Nanos measured) const;

  SimClockConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Participant> participants_;
  std::uint64_t next_order_ = 0;
  std::atomic<std::int64_t> now_ns_;
  Nanos horizon_;
  bool shutdown_ = false;
};

}  // namespace flyco::platform
