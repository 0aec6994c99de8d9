#pragma once

#include <memory>

#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/DiagnosticsPubSubTypes.h"

namespace diagnostics {

struct RelayConfig {
  std::string target_service = "echo_server/echo";
  double timeout_s = 5.0;
  template <class Archive>
  void serialize(Archive& a) {
    a.field("target_service", target_service, "the echo service calls are forwarded to");
    a.field("timeout_s", timeout_s, "timeout of the forwarded call [s]", stap::config::Range{0.01, 600});
  }
};

/// Serves `<name>/echo` by forwarding each call to another echo service and returning its reply, with this
/// component added to `served_by`: a call that crosses two components, as the planner's calls to the skill
/// server will. The target's TIMEOUT or error comes back as the relay's reply status.
class Relay : public stap::dds::Component {
 public:
  explicit Relay(stap::dds::ComponentOptions options);
  ~Relay() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  using Client = stap::dds::ServiceClient<stap::msg::EchoRequestPubSubType, stap::msg::EchoReplyPubSubType>;
  RelayConfig config_;
  std::unique_ptr<Client> client_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::EchoRequestPubSubType, stap::msg::EchoReplyPubSubType>> service_;
};

}  // namespace diagnostics
