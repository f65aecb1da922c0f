// SPDX-License-Identifier: Apache-2.0
#include "flyco/platform/worker_pool.hpp"

namespace flyco::platform {

WorkerPool::WorkerPool(std::size_t workers) {
  threads_.reserve(workers);
  for (std::size_t i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

bool WorkerPool::take(std::size_t& index) {
  if (item_ == nullptr || next_ >= count_) return false;
  index = next_++;
  return true;
}

void WorkerPool::run(std::size_t count, const std::function<void(std::size_t)>& item) {
  if (count == 0) return;
  std::unique_lock lock(mutex_);
  item_ = &item;
  count_ = count;
  next_ = done_ = 0;
  ++generation_;
  wake_.notify_all();
  // The caller works too, so a pool of n workers runs n + 1 items at once.
  for (std::size_t i = 0; take(i);) {
    lock.unlock();
    item(i);
    lock.lock();
    ++done_;
  }
  finished_.wait(lock, [&] { return done_ == count_; });
  item_ = nullptr;
}

void WorkerPool::work() {
  std::size_t seen = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (generation_ != seen && item_ != nullptr); });
    if (stop_) return;
    seen = generation_;
    for (std::size_t i = 0; take(i);) {
      const auto* item = item_;
      lock.unlock();
      (*item)(i);
      lock.lock();
      if (++done_ == count_) finished_.notify_all();
    }
  }
}

}  // namespace flyco::platform
