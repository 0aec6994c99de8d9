#pragma once

#include <memory>

#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/TaskPlannerPubSubTypes.h"
#include "task_planner_server/enumeration_service.hpp"

namespace task_planner_server {

/// PDDL task planning as a component (DESIGN §4). Service under its name:
///   enumerate  EnumerateRequest → EnumerateReply: the skeletons that reach a goal, shortest first, with the
///              symbolic state after every step (enumeration_service.hpp validates and answers)
/// The domains and problems are config/pddl's (parameter pddl_dir) or given as text; a goal may be given over
/// a scene, whose initial state the geometric predicate evaluator reads.
class TaskPlannerServer : public stap::dds::Component {
 public:
  explicit TaskPlannerServer(stap::dds::ComponentOptions options);
  ~TaskPlannerServer() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  TaskPlannerConfig config_;
  std::unique_ptr<EnumerationService> service_;
  std::unique_ptr<
      stap::dds::ServiceServer<stap::msg::EnumerateRequestPubSubType, stap::msg::EnumerateReplyPubSubType>>
      enumerate_;
};

}  // namespace task_planner_server
