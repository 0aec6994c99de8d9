#pragma once

/// @file
/// A small fixed-size thread pool for data-parallel loops over the batch. The calling thread is worker 0 and
/// works too; `size() - 1` threads are started once and wait (a short spin, then a condition variable)
/// between jobs, so a training loop pays neither thread creation nor, usually, a wake-up per layer.
///
/// Results never depend on the number of threads: callers split work into tasks whose boundaries depend on
/// the problem size only (see stap::nn::plan_batch_chunks), and whichever thread runs a task computes the same
/// bits.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace stap::nn {

class ThreadPool {
 public:
  /// @param num_threads total threads including the caller, ≥ 1 (1: everything runs inline).
  /// @param spin_microseconds how long an idle worker polls for the next job before it sleeps.
  explicit ThreadPool(int num_threads, int spin_microseconds = 100);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs fn(task, worker) for task = 0..num_tasks-1 and returns when all are done. `worker` is in
  /// [0, size()) and identifies the executing thread (for per-thread scratch memory). Tasks are claimed
  /// dynamically. fn must not throw. Not re-entrant: one run() at a time per pool.
  template <class F>
  void run(int num_tasks, F&& fn) {
    using Fn = std::remove_reference_t<F>;
    if (num_tasks <= 0) return;
    if (num_tasks == 1 || workers_.empty()) {
      for (int t = 0; t < num_tasks; ++t) fn(t, 0);
      return;
    }
    run_erased(num_tasks, [](void* ctx, int task, int worker) { (*static_cast<Fn*>(ctx))(task, worker); },
               const_cast<void*>(static_cast<const void*>(&fn)));
  }

 private:
  using Erased = void (*)(void*, int, int);
  void run_erased(int num_tasks, Erased fn, void* ctx);
  void worker_loop(int worker);
  void work_on_current_job(int worker);

  std::vector<std::thread> workers_;
  const int spin_microseconds_;

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> next_task_{0};
  std::atomic<int> busy_workers_{0};
  int num_tasks_ = 0;
  Erased fn_ = nullptr;
  void* ctx_ = nullptr;
  bool stop_ = false;
};

}  // namespace stap::nn
