// SPDX-License-Identifier: Apache-2.0
#include "flyco/platform/sim_clock.hpp"

#include <algorithm>
#include <cassert>
#include <limits>

namespace flyco::platform {

SimClock::SimClock(SimClockConfig config)
    : config_(config), now_ns_(config.start.count()), horizon_(config.start) {}

SimClock::~SimClock() { shutdown(); }

void SimClock::set_compute_charge(ComputeCharge charge, double compute_scale, Nanos fixed_charge) {
  std::lock_guard lock(mutex_);
  assert(participants_.empty() && "compute charge changed while the simulation runs");
  config_.charge = charge;
  config_.compute_scale = compute_scale;
  config_.fixed_charge = fixed_charge;
}

void SimClock::attach(std::string name, int priority) {
  std::uint64_t order = 0;
  {
    std::lock_guard lock(mutex_);
    order = next_order_++;
  }
  attach(std::move(name), priority, order);
}

void SimClock::attach(std::string name, int priority, std::uint64_t order) {
  std::lock_guard lock(mutex_);
  assert(find_caller() == nullptr && "thread attached twice");
  Participant p;
  p.thread = std::this_thread::get_id();
  p.name = std::move(name);
  p.priority = priority;
  p.order = order;
  participants_.push_back(std::move(p));
}

void SimClock::detach() {
  std::lock_guard lock(mutex_);
  const auto self = std::this_thread::get_id();
  std::erase_if(participants_, [&](const Participant& p) { return p.thread == self; });
  dispatch();
}

std::size_t SimClock::participant_count() const {
  std::lock_guard lock(mutex_);
  return participants_.size();
}

Nanos SimClock::now() const noexcept { return Nanos{now_ns_.load(std::memory_order_acquire)}; }

SimClock::Participant* SimClock::find_caller() {
  const auto self = std::this_thread::get_id();
  for (auto& p : participants_) {
    if (p.thread == self) return &p;
  }
  return nullptr;
}

bool SimClock::any_runnable() const {
  return std::any_of(participants_.begin(), participants_.end(),
                     [](const Participant& p) { return p.state != State::kSleeping; });
}

// Called with the mutex held whenever a participant goes to sleep or leaves, or the horizon
// moves. Releases the next participant in lockstep order, or parks time at the horizon.
void SimClock::dispatch() {
  if (shutdown_ || any_runnable()) return;
  Participant* next = nullptr;
  for (auto& p : participants_) {
    const bool earlier =
        next == nullptr || p.deadline < next->deadline ||
        (p.deadline == next->deadline &&
         (p.priority > next->priority || (p.priority == next->priority && p.order < next->order)));
    if (earlier) next = &p;
  }
  if (next != nullptr && next->deadline <= horizon_) {
    if (next->deadline.count() > now_ns_.load(std::memory_order_relaxed)) {
      now_ns_.store(next->deadline.count(), std::memory_order_release);
    }
    next->state = State::kReleased;
  } else if (horizon_.count() > now_ns_.load(std::memory_order_relaxed)) {
    now_ns_.store(horizon_.count(), std::memory_order_release);
  }
  changed_.notify_all();
}

bool SimClock::sleep_until(Nanos deadline) noexcept {
  std::unique_lock lock(mutex_);
  if (shutdown_) return false;
  Participant* self = find_caller();
  if (self == nullptr) {
    // Not a participant (an observer thread): wait for time to pass without holding it back.
    changed_.wait(lock, [&] { return shutdown_ || now() >= deadline; });
    return !shutdown_;
  }
  self->deadline = deadline;
  self->state = State::kSleeping;
  dispatch();
  // The vector may reallocate while we wait (another thread attaching), so look ourselves up
  // again after every wake-up instead of keeping the pointer.
  changed_.wait(lock, [&] {
    if (shutdown_) return true;
    const Participant* p = find_caller();
    return p != nullptr && p->state == State::kReleased;
  });
  if (shutdown_) return false;
  find_caller()->state = State::kRunning;
  return true;
}

Nanos SimClock::charge_for(Nanos measured) const {
  switch (config_.charge) {
    case ComputeCharge::kMeasured:
      return Nanos{static_cast<std::int64_t>(static_cast<double>(measured.count()) *
                                             config_.compute_scale)};
    case ComputeCharge::kFixed:
      return config_.fixed_charge;
    case ComputeCharge::kNone:
      return Nanos{0};
  }
  return Nanos{0};
}

bool SimClock::charge_compute(Nanos measured) noexcept {
  const Nanos cost = charge_for(measured);
  if (cost <= Nanos{0}) {
    std::lock_guard lock(mutex_);
    return !shutdown_;
  }
  return sleep_until(now() + cost);
}

void SimClock::advance_to(Nanos t) {
  std::unique_lock lock(mutex_);
  assert(find_caller() == nullptr && "a participant cannot drive the clock");
  if (t > horizon_) horizon_ = t;
  dispatch();
  changed_.wait(lock, [&] {
    if (shutdown_) return true;
    if (any_runnable()) return false;
    return std::all_of(participants_.begin(), participants_.end(),
                       [&](const Participant& p) { return p.deadline > horizon_; });
  });
  if (!shutdown_ && now_ns_.load(std::memory_order_relaxed) < horizon_.count()) {
    now_ns_.store(horizon_.count(), std::memory_order_release);
  }
}

void SimClock::shutdown() noexcept {
  std::lock_guard lock(mutex_);
  shutdown_ = true;
  changed_.notify_all();
}

}  // namespace flyco::platform
