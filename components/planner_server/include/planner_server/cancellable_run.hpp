#pragma once

/// The state a component keeps to serve Cancel beside a long request (planner_server's plan, the executive's
/// solve): whether one runs, and the cancel flag its planner polls (stap::planning::PlanningTermination).

#include <atomic>

#include "stap_interfaces/msg/Planner.h"

namespace planner_server {

class CancellableRun {
 public:
  /// Marks a request as running, with a fresh cancel flag, for the guard's lifetime.
  class Scope {
   public:
    explicit Scope(CancellableRun& run) : run_(run) {
      run_.cancel_ = false;
      run_.running_ = true;
    }
    ~Scope() { run_.running_ = false; }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    CancellableRun& run_;
  };

  /// The Cancel service: sets the flag when a request runs; was_running says whether one did.
  stap::msg::CancelReply cancel(const stap::msg::CancelRequest& request) {
    stap::msg::CancelReply reply;
    reply.header(request.header());
    reply.was_running(running_.load());
    if (reply.was_running()) cancel_ = true;
    return reply;
  }
  /// Cancels whatever runs (shutdown).
  void cancel_all() { cancel_ = true; }
  std::atomic<bool>* flag() { return &cancel_; }

 private:
  std::atomic<bool> cancel_{false};
  std::atomic<bool> running_{false};
};

}  // namespace planner_server
