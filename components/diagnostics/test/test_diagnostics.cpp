#include <gtest/gtest.h>

#include <cmath>

#include "diagnostics/echo_server.hpp"
#include "diagnostics/relay.hpp"

namespace diagnostics {
namespace {

using namespace std::chrono_literals;
using Client = stap::dds::ServiceClient<stap::msg::EchoRequestPubSubType, stap::msg::EchoReplyPubSubType>;

// Domains 70-79 belong to this file.
std::shared_ptr<stap::dds::Participant> participant(int domain, const std::string& name) {
  stap::dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = name;
  return std::make_shared<stap::dds::Participant>(options);
}

stap::msg::EchoRequest request(const std::string& text) {
  stap::msg::EchoRequest r;
  r.text(text);
  return r;
}

TEST(Diagnostics, RelayForwardsToTheEchoServerInOneSharedParticipant) {
  // Composition: both components on one participant, as stap_container runs them.
  auto shared = participant(70, "container");
  stap::dds::ComponentOptions echo_options;
  echo_options.name = "echo_server";
  echo_options.participant = shared;
  EchoServer echo(echo_options);
  stap::dds::ComponentOptions relay_options;
  relay_options.name = "relay";
  relay_options.participant = shared;
  Relay relay(relay_options);
  echo.bring_up();
  relay.bring_up();

  Client client(participant(70, "tool"), "relay/echo");
  const auto reply = client.call(request("through the graph"), {10s, 500ms});
  ASSERT_EQ(reply.status().code(), stap::msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.text(), "through the graph");
  EXPECT_EQ(reply.served_by(), "relay -> echo_server");
}

TEST(Diagnostics, RelayReportsADeadTarget) {
  stap::dds::ComponentOptions relay_options;
  relay_options.name = "relay";
  relay_options.participant_options.domain_id = 71;
  Relay relay(relay_options);
  relay.set_parameters({{"timeout_s", YAML::Load("0.3")}});
  relay.bring_up();
  Client client(participant(71, "tool"), "relay/echo");
  const auto reply = client.call(request("anyone?"), {10s, 0ms});
  EXPECT_EQ(reply.status().code(), stap::msg::STATUS_TIMEOUT);
  EXPECT_NE(reply.status().message().find("via relay"), std::string::npos) << reply.status().message();
}

TEST(Diagnostics, EchoServerRejectsMalformedRequestsAndKeepsServing) {
  stap::dds::ComponentOptions options;
  options.name = "echo_server";
  options.participant_options.domain_id = 72;
  EchoServer echo(options);
  echo.set_parameters({{"max_payload_bytes", YAML::Load("1000")}});
  echo.bring_up();
  Client client(participant(72, "tool"), "echo_server/echo");
  auto expect_invalid = [&](const stap::msg::EchoRequest& r, const std::string& words) {
    const auto reply = client.call(r, {10s, 500ms});
    EXPECT_EQ(reply.status().code(), stap::msg::STATUS_INVALID_ARGUMENT);
    EXPECT_NE(reply.status().message().find(words), std::string::npos) << reply.status().message();
  };
  expect_invalid(request(""), "text");
  auto nan = request("nan");
  nan.values({0.5, std::nan("")});
  expect_invalid(nan, "values[1]");
  auto big = request("big");
  big.payload(std::vector<uint8_t>(2000));
  expect_invalid(big, "max_payload_bytes");
  auto slow = request("slow");
  slow.delay_s(60);
  expect_invalid(slow, "delay_s");
  const auto fine = client.call(request("fine"), {10s, 500ms});
  EXPECT_EQ(fine.status().code(), stap::msg::STATUS_OK);
  EXPECT_EQ(fine.executions(), 5u) << "rejected requests were executed (validated) too";
}

}  // namespace
}  // namespace diagnostics
