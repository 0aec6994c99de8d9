#pragma once

// Worker processes for batch jobs whose library code is process-global (ODE's random generator): the parent
// forks `workers` children, feeds item indices to them through one queue pipe (whichever child is free takes
// the next item, so slow items do not pile up on one worker), and receives their fixed-size reports through a
// second pipe while it draws progress. A child that throws or dies is counted, the others go on.

#include <array>
#include <cstdint>
#include <functional>

namespace stap::apps {

/// A message from a worker: which item, and up to six counters of the job's own meaning.
struct WorkerReport {
  std::uint32_t worker = 0;
  std::uint32_t item = 0;
  std::array<std::int64_t, 6> values{};
};

/// What a worker process sees.
class WorkerContext {
 public:
  WorkerContext(int worker, int queue_fd, int report_fd) : worker_(worker), queue_(queue_fd), report_(report_fd) {}
  int worker() const { return worker_; }
  /// The next item index; false once the queue is exhausted.
  bool next_item(std::uint32_t& item) const;
  /// Sends a report to the parent (atomic: far below PIPE_BUF).
  void report(WorkerReport r) const;

 private:
  int worker_, queue_, report_;
};

struct ProcessPoolCallbacks {
  /// The body of a worker process; its return value is the child's exit status.
  std::function<int(const WorkerContext&)> work;
  /// In the parent, for every report received.
  std::function<void(const WorkerReport&)> on_report;
  /// In the parent, about every `tick_seconds` and once at the end (`final` true).
  std::function<void(bool final)> on_tick;
  double tick_seconds = 0.25;
};

/// Runs items 0 … items−1 over min(workers, items) processes; returns the number of workers that failed
/// (exit status ≠ 0, an exception or a signal). @throws std::runtime_error when a pipe or fork fails.
int run_process_pool(int workers, std::uint32_t items, const ProcessPoolCallbacks& callbacks);

}  // namespace stap::apps
