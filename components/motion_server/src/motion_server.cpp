#include "motion_server/motion_server.hpp"

#include "stap_core/errors.hpp"
#include "stap_dds/component_registry.hpp"
#include "stap_dds/service_status.hpp"

namespace motion_server {

MotionServer::MotionServer(stap::dds::ComponentOptions options)
    : stap::dds::Component("motion_server::MotionServer", std::move(options)) {
  declare_parameters(&config_, stap::dds::ParameterSet::Validator<MotionServerConfig>([](const MotionServerConfig& c) {
    std::string error;
    try {
      c.planner.validate();
    } catch (const stap::InvalidArgumentError& e) {
      error = e.what();
    }
    return error;
  }));
}

MotionServer::~MotionServer() { shut_down(); }

stap::dds::TransitionResult MotionServer::on_configure() {
  service_ = create_service<stap::msg::PlanTransitRequestPubSubType, stap::msg::PlanTransitReplyPubSubType>(
      name() + "/plan_transit", [this](const stap::msg::PlanTransitRequest& request) {
        return plan_transit(request, parameters_copy(config_), model_);
      });
  return stap::dds::TransitionResult::ok();
}

stap::dds::TransitionResult MotionServer::on_cleanup() {
  service_.reset();
  return stap::dds::TransitionResult::ok();
}

}  // namespace motion_server

STAP_REGISTER_COMPONENT(motion_server::MotionServer, "motion_server::MotionServer", "motion_server")
