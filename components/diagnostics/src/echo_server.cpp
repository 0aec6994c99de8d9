#include "diagnostics/echo_server.hpp"

#include <cmath>
#include <thread>

#include "stap_dds/component_registry.hpp"
#include "stap_dds/service_status.hpp"

namespace diagnostics {

std::string validate_echo_request(const stap::msg::EchoRequest& request, const EchoServerConfig& limits) {
  if (request.text().empty()) return "text must not be empty";
  if (static_cast<int64_t>(request.payload().size()) > limits.max_payload_bytes) {
    return "payload of " + std::to_string(request.payload().size()) + " bytes is over max_payload_bytes (" +
           std::to_string(limits.max_payload_bytes) + ")";
  }
  if (static_cast<int>(request.values().size()) > limits.max_values) {
    return "values has " + std::to_string(request.values().size()) + " entries, more than max_values (" +
           std::to_string(limits.max_values) + ")";
  }
  for (std::size_t i = 0; i < request.values().size(); ++i) {
    if (!std::isfinite(request.values()[i])) return "values[" + std::to_string(i) + "] is not finite";
  }
  if (!std::isfinite(request.delay_s()) || request.delay_s() < 0 || request.delay_s() > 10) {
    return "delay_s must be in [0, 10] s";
  }
  return "";
}

EchoServer::EchoServer(stap::dds::ComponentOptions options)
    : stap::dds::Component("diagnostics::EchoServer", std::move(options)) {
  declare_parameters(&config_);
}

EchoServer::~EchoServer() { shut_down(); }

stap::dds::TransitionResult EchoServer::on_configure() {
  service_ = create_service<stap::msg::EchoRequestPubSubType, stap::msg::EchoReplyPubSubType>(
      name() + "/echo", [this](const stap::msg::EchoRequest& request) { return echo(request); });
  return stap::dds::TransitionResult::ok();
}

stap::dds::TransitionResult EchoServer::on_cleanup() {
  service_.reset();
  return stap::dds::TransitionResult::ok();
}

stap::msg::EchoReply EchoServer::echo(const stap::msg::EchoRequest& request) {
  const std::string reason = validate_echo_request(request, parameters_copy(config_));
  if (!reason.empty()) throw stap::dds::ServiceError(stap::msg::STATUS_INVALID_ARGUMENT, reason);
  if (request.delay_s() > 0) std::this_thread::sleep_for(std::chrono::duration<double>(request.delay_s()));
  stap::msg::EchoReply reply;
  reply.text(request.text());
  reply.values(request.values());
  reply.payload(request.payload());
  reply.served_by(name());
  reply.executions(service_->executed() + 1);
  return reply;
}

}  // namespace diagnostics

STAP_REGISTER_COMPONENT(diagnostics::EchoServer, "diagnostics::EchoServer", "echo_server")
