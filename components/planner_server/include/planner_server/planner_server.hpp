#pragma once

#include <atomic>
#include <memory>

#include "planner_server/cancellable_run.hpp"
#include "planner_server/planning_service.hpp"
#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_nn/skill_library.hpp"
#include "stap_nn/thread_pool.hpp"

namespace planner_server {

/// STAP planning as a component (DESIGN §4, §6). Services under its name:
///   plan    PlanRequest → PlanReply: the skeleton's actions, predicted success, per-step Q mean/std, the
///           predicted states and the planning time (planning_service.hpp validates the request)
///   cancel  CancelRequest → CancelReply: stops the running plan (it answers with plan_status "cancelled")
/// and the topic rt/stap/<name>/progress (PlanProgress after every planner iteration or batch).
///
/// The skills run in-process (parameter skills: in_process, a SkillLibrary from library_directory) or in a
/// skill_server (skills: skill_server, one skills/rollout call per batch). Plans run one at a time (queue of
/// 16); cancel is served beside a running plan. A plan whose requester leaves the graph (its process died) is
/// cancelled as a cancel request would.
class PlannerServer : public stap::dds::Component {
 public:
  explicit PlannerServer(stap::dds::ComponentOptions options);
  ~PlannerServer() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  stap::msg::PlanReply plan(const stap::msg::PlanRequest& request);

  PlannerServerConfig config_;
  std::unique_ptr<stap::nn::SkillLibrary> library_;
  std::unique_ptr<stap::nn::ThreadPool> pool_;
  std::unique_ptr<stap::planning::SkillModels> models_;
  std::unique_ptr<PlanningService> service_;
  CancellableRun run_;
  std::unique_ptr<stap::dds::Publisher<stap::msg::PlanProgressPubSubType>> progress_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::PlanRequestPubSubType, stap::msg::PlanReplyPubSubType>> plan_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::CancelRequestPubSubType, stap::msg::CancelReplyPubSubType>>
      cancel_service_;
};

}  // namespace planner_server
