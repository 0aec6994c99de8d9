#include "stap_nn/thread_pool.hpp"

#include <chrono>
#include <stdexcept>

namespace stap::nn {

namespace {
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}
using Clock = std::chrono::steady_clock;
}  // namespace

ThreadPool::ThreadPool(int num_threads, int spin_microseconds) : spin_microseconds_(spin_microseconds) {
  if (num_threads < 1) throw std::invalid_argument("ThreadPool: num_threads must be >= 1");
  workers_.reserve(static_cast<std::size_t>(num_threads - 1));
  for (int w = 1; w < num_threads; ++w) workers_.emplace_back([this, w] { worker_loop(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void ThreadPool::work_on_current_job(int worker) {
  while (true) {
    const int task = next_task_.fetch_add(1, std::memory_order_relaxed);
    if (task >= num_tasks_) return;
    fn_(ctx_, task, worker);
  }
}

void ThreadPool::run_erased(int num_tasks, Erased fn, void* ctx) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = fn;
    ctx_ = ctx;
    num_tasks_ = num_tasks;
    next_task_.store(0, std::memory_order_relaxed);
    busy_workers_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  work_on_current_job(0);
  // Wait for the workers: they usually finish at about the same time, so spin first.
  const auto deadline = Clock::now() + std::chrono::microseconds(spin_microseconds_);
  for (int i = 0; busy_workers_.load(std::memory_order_acquire) != 0; ++i) {
    cpu_relax();
    if ((i & 63) == 63 && Clock::now() > deadline) {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [this] { return busy_workers_.load(std::memory_order_acquire) == 0; });
      break;
    }
  }
}

void ThreadPool::worker_loop(int worker) {
  std::uint64_t seen = 0;
  while (true) {
    std::uint64_t g = generation_.load(std::memory_order_acquire);
    if (g == seen) {
      const auto deadline = Clock::now() + std::chrono::microseconds(spin_microseconds_);
      for (int i = 0; (g = generation_.load(std::memory_order_acquire)) == seen; ++i) {
        cpu_relax();
        if ((i & 63) == 63 && Clock::now() > deadline) break;
      }
      if (g == seen) {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
        g = generation_.load(std::memory_order_acquire);
      }
    }
    seen = g;
    {
      // stop_ is written under the mutex before the generation bump that woke us.
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) return;
    }
    work_on_current_job(worker);
    if (busy_workers_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> lock(mutex_);
      done_.notify_one();
    }
  }
}

}  // namespace stap::nn
