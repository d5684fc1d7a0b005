// A small fixed thread pool for CostNet: run(tasks, fn) executes fn(task, worker) for every task on
// the caller's thread plus (threads - 1) workers and returns when all are done. No allocation per
// run; the first exception thrown by a task is rethrown in the caller.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace trav_costmap::nn {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  int size() const { return static_cast<int>(workers_.size()) + 1; }
  /// fn(task, worker) for task in [0, tasks); worker in [0, size()).
  void run(int tasks, const std::function<void(int, int)>& fn);

 private:
  void workerLoop(int worker);
  void drain(int worker);
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int, int)>* fn_ = nullptr;
  int tasks_ = 0;
  std::atomic<int> next_{0};
  int busy_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace trav_costmap::nn
