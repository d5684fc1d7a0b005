// A small fixed thread pool of the engine (CostNet, FastScnn): run(tasks, fn) executes fn(task, worker) for every task on
// the caller's thread plus (threads - 1) workers and returns when all are done. No allocation per
// run; the first exception thrown by a task is rethrown in the caller.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace trav_costmap::nn {

/// A non-owning reference to a callable void(int task, int worker): unlike std::function it never
/// allocates, so run() stays allocation-free whatever the lambda captures.
class TaskRef {
 public:
  template <typename F>
  TaskRef(F& f) : obj_(&f), call_([](void* o, int t, int w) { (*static_cast<F*>(o))(t, w); }) {}  // NOLINT
  void operator()(int t, int w) const { call_(obj_, t, w); }

 private:
  void* obj_;
  void (*call_)(void*, int, int);
};

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  int size() const { return static_cast<int>(workers_.size()) + 1; }
  /// fn(task, worker) for task in [0, tasks); worker in [0, size()).
  void run(int tasks, TaskRef fn);

 private:
  void workerLoop(int worker);
  void drain(int worker);
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const TaskRef* fn_ = nullptr;
  int tasks_ = 0;
  std::atomic<int> next_{0};
  std::atomic<int> busy_{0};
  std::atomic<unsigned> generation_{0};
  bool stop_ = false;
  std::exception_ptr error_;
};

/// Splits [0, n) into contiguous ranges run as fn(begin, end, worker) on `pool` (nullptr or one
/// thread: fn(0, n, 0) on the caller's thread). About `per_thread` ranges per thread, so a thread
/// slowed by other load on a shared machine does not hold the others up.
template <typename F>
void parallelRanges(ThreadPool* pool, int n, F&& fn, int per_thread = 4) {
  if (n <= 0) return;
  if (pool == nullptr || pool->size() == 1 || n == 1) {
    fn(0, n, 0);
    return;
  }
  const int tasks = std::min(n, pool->size() * per_thread);
  auto task = [&](int t, int worker) {
    fn(static_cast<int>(static_cast<long long>(n) * t / tasks), static_cast<int>(static_cast<long long>(n) * (t + 1) / tasks),
       worker);
  };
  pool->run(tasks, task);
}

}  // namespace trav_costmap::nn
