#include "diagnostics/relay.hpp"

#include "stap_dds/component_registry.hpp"
#include "stap_dds/service_status.hpp"

namespace diagnostics {

Relay::Relay(stap::dds::ComponentOptions options) : stap::dds::Component("diagnostics::Relay", std::move(options)) {
  declare_parameters(&config_, stap::dds::ParameterSet::Validator<RelayConfig>([](const RelayConfig& c) {
    const std::string reason = stap::dds::validate_name(c.target_service);
    return reason.empty() ? reason : "target_service: " + reason;
  }));
}

Relay::~Relay() { shut_down(); }

stap::dds::TransitionResult Relay::on_configure() {
  const RelayConfig config = parameters_copy(config_);
  if (config.target_service == name() + "/echo") {
    return stap::dds::TransitionResult::failure("target_service must not be this relay's own service");
  }
  client_ = std::make_unique<Client>(participant(), config.target_service);
  service_ = create_service<stap::msg::EchoRequestPubSubType, stap::msg::EchoReplyPubSubType>(
      name() + "/echo", [this](const stap::msg::EchoRequest& request) {
        const RelayConfig current = parameters_copy(config_);
        const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(current.timeout_s * 1000));
        stap::msg::EchoReply reply = client_->call(request, stap::dds::CallOptions{timeout, std::chrono::milliseconds(500)});
        if (reply.status().code() == stap::msg::STATUS_OK) {
          reply.served_by(name() + " -> " + reply.served_by());
        } else {
          reply.status().message("via " + name() + ": " + reply.status().message());
        }
        return reply;
      });
  return stap::dds::TransitionResult::ok();
}

stap::dds::TransitionResult Relay::on_cleanup() {
  service_.reset();
  client_.reset();
  return stap::dds::TransitionResult::ok();
}

}  // namespace diagnostics

STAP_REGISTER_COMPONENT(diagnostics::Relay, "diagnostics::Relay", "relay")
