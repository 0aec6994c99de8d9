#pragma once

/// A planner_server as a stap::planning::Planner: plan() is one `<planner>/plan` call (the start snapshot,
/// the skeleton, method, preset, sample budget, seed, timeout). The termination's cancel flag is forwarded as
/// `<planner>/cancel` calls; the planner's progress (rt/stap/<planner>/progress, this client's requests only)
/// goes to the progress callback.

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "stap_dds/service_client.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_planning/planner.hpp"

namespace executive {

class RemotePlanner : public stap::planning::Planner {
 public:
  struct Options {
    std::string service = "planner";   ///< the planner_server's name
    std::string method = "policy_cem";
    std::string preset = "cpu";
    long long sample_budget = 0;       ///< 0: the preset's
    double timeout_s = 60.0;           ///< per plan (the termination's time limit, when shorter, wins)
    std::chrono::milliseconds call_margin{30000};  ///< DDS call timeout = timeout_s + this
    /// Asked while a plan runs; a non-empty answer (another component the solve needs died) cancels the plan
    /// and fails it UNAVAILABLE with that text, instead of finding out after planning.
    std::function<std::string()> dependency_lost;
  };
  RemotePlanner(std::shared_ptr<stap::dds::Participant> participant, Options options);
  ~RemotePlanner() override;

  std::string name() const override { return options_.method; }
  /// @throws stap::InvalidArgumentError when planner_server answers INVALID_ARGUMENT; stap::dds::ServiceError
  ///         with its code for its other errors (TIMEOUT when it does not answer, UNAVAILABLE when it or a
  ///         dependency died).
  stap::planning::PlanResult plan(const stap::planning::PlanningProblem& problem,
                                  const stap::planning::PlanningTermination& termination, std::uint64_t seed,
                                  const stap::planning::ProgressCallback& progress = {}) override;

 private:
  void on_progress(const stap::msg::PlanProgress& progress);

  Options options_;
  stap::dds::ServiceClient<stap::msg::PlanRequestPubSubType, stap::msg::PlanReplyPubSubType> plan_;
  stap::dds::ServiceClient<stap::msg::CancelRequestPubSubType, stap::msg::CancelReplyPubSubType> cancel_;
  std::mutex sink_mutex_;
  stap::planning::ProgressCallback sink_;
  stap::dds::Subscription<stap::msg::PlanProgressPubSubType> progress_;  // last: its callback uses the above
};

}  // namespace executive
