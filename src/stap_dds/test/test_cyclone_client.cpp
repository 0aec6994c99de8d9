// A client written with Eclipse Cyclone DDS calls a stap_dds service: every request is sent once, right after
// discovery, from a new participant, and every reply must arrive (no resend, no related_sample_identity).
// CTest runs this binary inside a private network namespace (in_loopback_namespace.sh); the Cyclone client
// refuses to run anywhere else and only ever uses config/dds/cyclone_loopback.xml.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "stap_dds/service_server.hpp"
#include "stap_interfaces/msg/DiagnosticsPubSubTypes.h"
#include "test_support.hpp"

namespace stap::dds {
namespace {

using namespace testing;
using Server = ServiceServer<stap::msg::EchoRequestPubSubType, stap::msg::EchoReplyPubSubType>;

stap::msg::EchoReply echo(const stap::msg::EchoRequest& request) {
  stap::msg::EchoReply reply;
  reply.text(request.text());
  return reply;
}

struct ClientRun {
  int status = -1;
  std::string output;
};

// Runs the Cyclone client against `service` on `domain` and collects what it prints.
ClientRun cyclone_client(int domain, const std::string& arguments) {
  const std::string command = std::string("STAP_DOMAIN_ID=") + std::to_string(domain) +
                              " CYCLONEDDS_URI=file://" STAP_CYCLONE_CONFIG " " STAP_CYCLONE_CLIENT " " + arguments +
                              " 2>&1";
  ClientRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) run.output += buffer.data();
  const int status = pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

TEST(CycloneClient, EveryOneShotRequestRightAfterDiscoveryIsAnswered) {
  auto participant = make_participant(50, "server");
  Server server(participant, "echo", echo);
  const ClientRun run = cyclone_client(50, "echo echo --trials 100 --timeout-ms 3000");
  std::printf("reply gate: %llu primers, %llu timeouts\n", static_cast<unsigned long long>(server.gate().primers()),
              static_cast<unsigned long long>(server.gate().timeouts()));
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("received 100 of 100 replies"), std::string::npos) << run.output;
  EXPECT_EQ(server.executed(), 100u);
  std::printf("%s", run.output.c_str());
}

// The control: with the gate off (replies written at once, as before), single-shot replies to Cyclone are lost.
// It shows that the test above can fail and what the gate prevents.
TEST(CycloneClient, WithoutTheReplyGateOneShotRepliesAreLost) {
  auto participant = make_participant(51, "server");
  ServiceOptions options;
  options.gate.enabled = false;
  Server server(participant, "echo", echo, options);
  const ClientRun run = cyclone_client(51, "echo echo --trials 12 --timeout-ms 500");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_NE(run.output.find("LOST"), std::string::npos) << run.output;
  std::printf("%s", run.output.c_str());
}

TEST(CycloneClient, RefusesToRunOutsideItsConfiguration) {
  const std::string command = "env -u CYCLONEDDS_URI " STAP_CYCLONE_CLIENT " echo echo >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 3);
}

}  // namespace
}  // namespace stap::dds
