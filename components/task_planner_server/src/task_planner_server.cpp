#include "task_planner_server/task_planner_server.hpp"

#include "stap_dds/component_registry.hpp"
#include "task_planner_server/pddl_files.hpp"

namespace task_planner_server {

namespace msg = stap::msg;

TaskPlannerServer::TaskPlannerServer(stap::dds::ComponentOptions options)
    : stap::dds::Component("task_planner_server::TaskPlannerServer", std::move(options)) {
  declare_parameters(&config_);
}

TaskPlannerServer::~TaskPlannerServer() { shut_down(); }

stap::dds::TransitionResult TaskPlannerServer::on_configure() {
  const TaskPlannerConfig config = parameters_copy(config_);
  try {
    resolve_pddl_dir(config.pddl_dir);  // a pddl_dir that does not exist fails the transition, not every call
  } catch (const std::exception& e) {
    return stap::dds::TransitionResult::failure(e.what());
  }
  service_ = std::make_unique<EnumerationService>(config);
  enumerate_ = create_service<msg::EnumerateRequestPubSubType, msg::EnumerateReplyPubSubType>(
      name() + "/enumerate", [this](const msg::EnumerateRequest& r) { return service_->enumerate(r); });
  return stap::dds::TransitionResult::ok();
}

stap::dds::TransitionResult TaskPlannerServer::on_cleanup() {
  enumerate_.reset();
  service_.reset();
  return stap::dds::TransitionResult::ok();
}

}  // namespace task_planner_server

STAP_REGISTER_COMPONENT(task_planner_server::TaskPlannerServer, "task_planner_server::TaskPlannerServer",
                        "task_planner")
