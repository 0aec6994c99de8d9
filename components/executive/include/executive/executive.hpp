#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "executive/journal.hpp"
#include "executive/sim_server_task.hpp"
#include "planner_server/cancellable_run.hpp"
#include "stap_core/config.hpp"
#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_interfaces/msg/SolveV2PubSubTypes.h"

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
  std::string task_planner_service = "task_planner";  ///< the task_planner_server's name (solve_v2 goals)
  double task_planning_call_timeout_s = 120.0;        ///< the enumerate call of a goal
  std::string pddl_dir;                     ///< TAMP problems; "" = STAP_PDDL_DIR, then the installed config/pddl
  // initial_state_source INITIAL_STATE_PERCEPTION (perception_source.hpp):
  std::string perception_service = "perception";  ///< the perception_server's name
  std::string perception_camera = "synthetic";    ///< synthetic: render sim_server's world; source: the server's frames
  bool perception_noise = true;                   ///< the synthetic camera's noise model
  double perception_call_timeout_s = 30.0;
  std::string journal_dir;  ///< "" = no journal; read when the executive is configured (journal.hpp)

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
    a.field("task_planner_service", task_planner_service, "component name of the task_planner_server");
    a.field("task_planning_call_timeout_s", task_planning_call_timeout_s, "timeout of the enumerate call of a goal",
            Range{0.1, 3600});
    a.field("pddl_dir", pddl_dir, "TAMP problem directory; empty: STAP_PDDL_DIR, then the installed config/pddl");
    a.field("perception_service", perception_service, "component name of the perception_server");
    a.field("perception_camera", perception_camera,
            "synthetic: the camera renders sim_server's world; source: perception_server's own frames (a real cell)",
            stap::config::Choices{"synthetic", "source"});
    a.field("perception_noise", perception_noise, "the synthetic camera's noise model (off: exact images)");
    a.field("perception_call_timeout_s", perception_call_timeout_s, "timeout of every perceive call",
            Range{0.1, 3600});
    a.field("journal_dir", journal_dir,
            "directory of the request journal (accepted solves; after a restart a resend of one is answered "
            "aborted, or its reply); empty: no journal; read at configure");
  }
};

/// The entry point for external tools (DESIGN §4). Services under its name:
///   solve   SolveRequest → SolveReply: resets sim_server to a task and seed (or sets a given snapshot, or
///           keeps its current world), plans the skeleton through planner_server and executes it step by
///           step in sim_server (closed loop: re-plan after every step; or open loop; or plan only), with
///           the outcome of every step, task success, planning time and optionally PNG frames
///   solve_v2  SolveRequestV2 → SolveReplyV2: the same for a task or a skeleton, and for a goal (a TAMP problem
///           of config/pddl, or a PDDL goal over the scene): task_planner_server enumerates the skeletons,
///           every one is planned (greedy: the first only), the highest predicted success wins (SCOD policy
///           CEM: ties to the lower uncertainty), and it is executed closed loop from its plan; the reply lists
///           every candidate
///   cancel  CancelRequest → CancelReply: stops the running solve (planning is cancelled, no further step runs)
/// and the topics rt/stap/<name>/progress (PlanProgress while planning), rt/stap/<name>/result (the last
/// SolveReply, latched) and rt/stap/<name>/result_v2 (the last SolveReplyV2, latched). Solves of both
/// versions run one at a time; up to queue_capacity wait per service, more get UNAVAILABLE. Bad
/// requests (unknown task, method, preset or skill, wrong arity, objects not in the scene, budgets or
/// timeouts out of range) get INVALID_ARGUMENT. With journal_dir set, every solve and solve_v2 request that
/// is accepted is journalled as it arrives, queued or not (journal.hpp): after a restart on the same journal_dir,
/// a resend (same header) of a request the previous run had not finished (running or still queued) is answered
/// aborted (UNAVAILABLE, SOLVE_STATUS_ABORTED), and of
/// one it had finished, its reply (the last kJournalKeep).
class Executive : public stap::dds::Component {
 public:
  explicit Executive(stap::dds::ComponentOptions options);
  ~Executive() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  stap::msg::SolveReply solve(const stap::msg::SolveRequest& request);
  stap::msg::SolveReplyV2 solve_v2(const stap::msg::SolveRequestV2& request);  // solve_v2.cpp
  /// The sim_server clients of a solve. Kept from solve to solve (made again when sim_service changes): they
  /// know the server that left the graph (SimServerTask::lost) and need no discovery per solve.
  SimServerTask& sim_task(const ExecutiveConfig& config);

  /// Finished and aborted requests the journal keeps for resends (as many as a service caches in memory).
  static constexpr std::size_t kJournalKeep = 32;

  ExecutiveConfig config_;
  std::unique_ptr<Journal> journal_;  // set in on_configure when journal_dir is; before the services exist
  std::mutex solving_;  // one solve at a time across solve and solve_v2 (one sim_server, one cancel flag)
  planner_server::CancellableRun run_;
  std::unique_ptr<SimServerTask> sim_;  // under solving_
  std::unique_ptr<stap::dds::Publisher<stap::msg::PlanProgressPubSubType>> progress_;
  std::unique_ptr<stap::dds::Publisher<stap::msg::SolveReplyPubSubType>> result_;
  std::unique_ptr<stap::dds::Publisher<stap::msg::SolveReplyV2PubSubType>> result_v2_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::SolveRequestPubSubType, stap::msg::SolveReplyPubSubType>>
      solve_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::SolveRequestV2PubSubType, stap::msg::SolveReplyV2PubSubType>>
      solve_v2_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::CancelRequestPubSubType, stap::msg::CancelReplyPubSubType>>
      cancel_service_;
};

}  // namespace executive
