#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "planner_server/cancellable_run.hpp"
#include "stap_core/config.hpp"
#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"

namespace executive {

struct ExecutiveConfig {
  std::string sim_service = "sim";          ///< the sim_server's name
  std::string planner_service = "planner";  ///< the planner_server's name
  double sim_call_timeout_s = 60.0;
  double plan_timeout_s = 60.0;             ///< per plan, for requests with timeout_s 0
  double max_timeout_s = 600.0;
  int max_sample_budget = 100000000;
  int queue_capacity = 4;                   ///< solve requests waiting behind the running one; more: UNAVAILABLE
  std::string tasks_dir;                    ///< "" = STAP_TASKS_DIR, then the installed config/tasks

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("sim_service", sim_service, "component name of the sim_server");
    a.field("planner_service", planner_service, "component name of the planner_server");
    a.field("sim_call_timeout_s", sim_call_timeout_s, "timeout of every sim_server call", Range{0.1, 3600});
    a.field("plan_timeout_s", plan_timeout_s, "planning time limit of a request with timeout_s 0", Range{0.001, 86400});
    a.field("max_timeout_s", max_timeout_s, "largest timeout_s a request may ask for", Range{0.001, 86400});
    a.field("max_sample_budget", max_sample_budget, "largest sample_budget a request may ask for",
            Range{1, 2000000000});
    a.field("queue_capacity", queue_capacity, "solve requests that may wait behind the running one (more get UNAVAILABLE)", Range{1, 64});
    a.field("tasks_dir", tasks_dir, "task directory; empty: STAP_TASKS_DIR, then the installed tasks");
  }
};

/// The entry point for external tools (DESIGN §4). Services under its name:
///   solve   SolveRequest → SolveReply: resets sim_server to a task and seed (or sets a given snapshot, or
///           keeps its current world), plans the skeleton through planner_server and executes it step by
///           step in sim_server (closed loop: re-plan after every step; or open loop; or plan only), with
///           the outcome of every step, task success, planning time and optionally PNG frames
///   cancel  CancelRequest → CancelReply: stops the running solve (planning is cancelled, no further step runs)
/// and the topics rt/stap/<name>/progress (PlanProgress while planning) and rt/stap/<name>/result (the last
/// SolveReply, latched). Solves run one at a time; up to queue_capacity wait, more get UNAVAILABLE. Bad
/// requests (unknown task, method, preset or skill, wrong arity, objects not in the scene, budgets or
/// timeouts out of range) get INVALID_ARGUMENT.
class Executive : public stap::dds::Component {
 public:
  explicit Executive(stap::dds::ComponentOptions options);
  ~Executive() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  stap::msg::SolveReply solve(const stap::msg::SolveRequest& request);

  ExecutiveConfig config_;
  planner_server::CancellableRun run_;
  std::unique_ptr<stap::dds::Publisher<stap::msg::PlanProgressPubSubType>> progress_;
  std::unique_ptr<stap::dds::Publisher<stap::msg::SolveReplyPubSubType>> result_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::SolveRequestPubSubType, stap::msg::SolveReplyPubSubType>>
      solve_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::CancelRequestPubSubType, stap::msg::CancelReplyPubSubType>>
      cancel_service_;
};

}  // namespace executive
