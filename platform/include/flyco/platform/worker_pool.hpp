// SPDX-License-Identifier: Apache-2.0
#pragma once
// A fixed set of worker threads that run the items of one batch in parallel and return when all
// are done: how the 1 Hz global planner solves its per-group routes at once (paper, "Route
// determination in parallel"). Threads are made once, at construction; a batch takes a mutex
// and a condition variable, so this is for deliberative threads, never a real-time loop. With
// zero workers, run() does every item on the calling thread.
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace flyco::platform {

class WorkerPool {
 public:
  explicit WorkerPool(std::size_t workers);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Calls item(i) for every i in [0, count), on the workers and the calling thread together.
  void run(std::size_t count, const std::function<void(std::size_t)>& item);
  std::size_t workers() const { return threads_.size(); }

 private:
  void work();
  bool take(std::size_t& index);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void(std::size_t)>* item_ = nullptr;
  std::size_t count_ = 0, next_ = 0, done_ = 0;
  std::size_t generation_ = 0;
  bool stop_ = false;
};

}  // namespace flyco::platform
