#pragma once

#include <memory>

#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/DiagnosticsPubSubTypes.h"

namespace diagnostics {

struct EchoServerConfig {
  int64_t max_payload_bytes = 64 << 20;
  int max_values = 4096;
  template <class Archive>
  void serialize(Archive& a) {
    a.field("max_payload_bytes", max_payload_bytes, "largest payload accepted [bytes]",
            stap::config::Range{0, 1 << 30});
    a.field("max_values", max_values, "largest values list accepted", stap::config::Range{0, 1 << 20});
  }
};

/// Answers `<name>/echo` with the request's text, values and payload: the smallest real service, used to check
/// that a graph is up and to measure round trips. Validates like every STAP service: empty text, non-finite
/// values, oversize lists or payloads and delays outside [0, 10] s get INVALID_ARGUMENT.
class EchoServer : public stap::dds::Component {
 public:
  explicit EchoServer(stap::dds::ComponentOptions options);
  ~EchoServer() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  stap::msg::EchoReply echo(const stap::msg::EchoRequest& request);

  EchoServerConfig config_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::EchoRequestPubSubType, stap::msg::EchoReplyPubSubType>> service_;
};

/// Validates an echo request against the limits; returns "" when valid, otherwise the reason.
std::string validate_echo_request(const stap::msg::EchoRequest& request, const EchoServerConfig& limits);

}  // namespace diagnostics
