// SPDX-License-Identifier: Apache-2.0
#include "flyco/platform/thread_group.hpp"

#include <cstring>

namespace flyco::platform {

ThreadGroup::~ThreadGroup() {
  request_stop();
  join();
}

void ThreadGroup::add(const ThreadSpec& spec, ThreadBody body) {
  auto e = std::make_unique<Entry>();
  e->spec = spec;
  e->body = std::move(body);
  e->group = this;
  e->index = entries_.size();
  entries_.push_back(std::move(e));
}

void* ThreadGroup::thread_main(void* arg) {
  auto* e = static_cast<Entry*>(arg);
  e->group->run_entry(*e);
  return nullptr;
}

void ThreadGroup::run_entry(Entry& e) {
  StartedThread& info = started_[e.index];
  if (options_.realtime) {
    const Status s = apply_scheduling(e.spec, info.requested_cpus);
    if (!s) e.error = s.message();
  } else {
    set_thread_name(e.spec.name);
  }
  info.applied = read_scheduling();
  const bool lockstep = options_.lockstep != nullptr && e.spec.periodic();
  // Table order breaks ties between equal priorities, so runs repeat whichever thread the OS
  // happened to start first.
  if (lockstep) options_.lockstep->attach(std::string(e.spec.name), e.spec.priority, e.index);

  barrier_->arrive_and_wait();  // 1: every thread has applied its scheduling
  barrier_->arrive_and_wait();  // 2: start() has decided
  if (go_.load(std::memory_order_acquire)) e.body(stop_);
  if (lockstep) options_.lockstep->detach();
}

Status ThreadGroup::start() {
  const int n_cpus = [] {
    const CpuSet online = online_cpus();
    return online.highest() + 1;
  }();
  started_.clear();
  for (const auto& e : entries_) {
    StartedThread s;
    s.spec = e->spec;
    s.requested_cpus = options_.fold_cpus ? fold_cpus(e->spec.cpus, n_cpus) : e->spec.cpus;
    started_.push_back(s);
  }
  barrier_ = std::make_unique<std::barrier<>>(static_cast<std::ptrdiff_t>(entries_.size() + 1));

  std::string errors;
  for (auto& e : entries_) {
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, e->spec.stack_bytes);
    const int err = pthread_create(&e->handle, &attr, &ThreadGroup::thread_main, e.get());
    pthread_attr_destroy(&attr);
    if (err != 0) {
      errors += "thread '" + std::string(e->spec.name) + "': pthread_create failed: " +
                std::strerror(err) + "\n";
      // This thread never reaches the barrier: take its place in both phases.
      barrier_->arrive_and_drop();
      continue;
    }
    e->created = true;
  }

  barrier_->arrive_and_wait();  // 1
  for (const auto& e : entries_) {
    if (!e->error.empty()) errors += e->error + "\n";
  }
  const bool ok = errors.empty();
  go_.store(ok, std::memory_order_release);
  barrier_->arrive_and_wait();  // 2
  if (!ok) {
    join();
    if (!errors.empty() && errors.back() == '\n') errors.pop_back();
    return Status::error(errors);
  }
  return Status::ok();
}

void ThreadGroup::join() {
  for (auto& e : entries_) {
    if (e->created) {
      pthread_join(e->handle, nullptr);
      e->created = false;
    }
  }
}

}  // namespace flyco::platform
