#include "skill_server/skill_server.hpp"

#include "stap_dds/component_registry.hpp"
#include "stap_dds/names.hpp"

namespace skill_server {

namespace msg = stap::msg;

SkillServer::SkillServer(stap::dds::ComponentOptions options)
    : stap::dds::Component("skill_server::SkillServer", std::move(options)) {
  declare_parameters(&config_);
}

SkillServer::~SkillServer() { shut_down(); }

stap::dds::TransitionResult SkillServer::on_configure() {
  try {
    service_ = std::make_unique<SkillService>(parameters_copy(config_));
  } catch (const std::exception& e) {
    return stap::dds::TransitionResult::failure("cannot load the skill library: " + std::string(e.what()));
  }
  info_ = std::make_unique<stap::dds::Publisher<msg::SkillLibraryInfoPubSubType>>(
      participant(), stap::dds::topic_name(name() + "/info"), stap::dds::QosPreset::kLatchedState);
  info_->publish(service_->info());
  policy_action_ = create_service<msg::PolicyActionRequestPubSubType, msg::PolicyActionReplyPubSubType>(
      name() + "/policy_action", [this](const msg::PolicyActionRequest& r) { return service_->policy_action(r); });
  rollout_ = create_service<msg::RolloutRequestPubSubType, msg::RolloutReplyPubSubType>(
      name() + "/rollout", [this](const msg::RolloutRequest& r) { return service_->rollout(r); });
  return stap::dds::TransitionResult::ok();
}

stap::dds::TransitionResult SkillServer::on_cleanup() {
  rollout_.reset();
  policy_action_.reset();
  info_.reset();
  service_.reset();
  return stap::dds::TransitionResult::ok();
}

}  // namespace skill_server

STAP_REGISTER_COMPONENT(skill_server::SkillServer, "skill_server::SkillServer", "skill_server")
