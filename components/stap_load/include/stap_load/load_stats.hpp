#pragma once

// What stap_load measures, without DDS: latency percentiles, the tally of replies per request, and a process's
// resident memory from /proc.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace stap_load {

/// The q-quantile (0..1) of `values` by the nearest-rank method (p99 of 100 values: the 99th smallest).
/// @throws std::invalid_argument when `values` is empty or q is outside [0, 1].
double quantile(std::vector<double> values, double q);

/// VmRSS of process `pid` in KiB, from /proc/PID/status. @throws std::runtime_error when it cannot be read.
std::int64_t resident_kib(int pid);
/// The VmRSS line of a /proc/PID/status text in KiB. @throws std::runtime_error when there is none.
std::int64_t resident_kib_from_status(const std::string& status_text);

/// One request's outcome as the client saw it.
struct Outcome {
  std::string status;      ///< the reply's status code name, e.g. "STATUS_OK"
  bool queue_full = false;  ///< UNAVAILABLE because the server's queue was full (the documented refusal)
  double latency_s = 0;
  bool executed = false;     ///< solve: the plan was executed on the simulator
  bool task_success = false;  ///< solve: every step succeeded
};

/// Every request's outcome, and whether each got exactly one reply.
struct Tally {
  std::uint64_t sent = 0;
  std::vector<Outcome> outcomes;  // one per reply, in completion order

  /// Replies whose status is neither OK nor the queue-full UNAVAILABLE (a timeout counts: no reply came).
  std::uint64_t unexpected() const;
  std::map<std::string, std::uint64_t> by_status() const;
  /// sent == replies and nothing unexpected.
  bool exactly_one_reply_each() const;
};

}  // namespace stap_load
