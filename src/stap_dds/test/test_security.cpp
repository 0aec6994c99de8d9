// DDS Security of the stap_dds runtime with a keystore from launch_scripts/security.sh: authenticated and
// permitted participants talk; a participant without credentials, or with a certificate of another CA, sees
// nothing and is heard by nobody; permissions that deny a topic forbid publishing on it; and the payload of a
// secured call never crosses the wire in plain text.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include <unistd.h>

#include "stap_dds/errors.hpp"
#include "stap_dds/security.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/service_server.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_interfaces/msg/DiagnosticsPubSubTypes.h"

namespace stap::dds {
namespace {

using namespace std::chrono_literals;
using Server = ServiceServer<stap::msg::EchoRequestPubSubType, stap::msg::EchoReplyPubSubType>;
using Client = ServiceClient<stap::msg::EchoRequestPubSubType, stap::msg::EchoReplyPubSubType>;

const std::filesystem::path& keystores() {
  static const std::filesystem::path root = [] {
    const auto dir = std::filesystem::temp_directory_path() / ("stap_security_test_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    // The graph's CA with a server, a client and an identity without grants; and another CA's client.
    const std::string script = STAP_SECURITY_SCRIPT;
    const std::string ours = script + " create-keystore " + (dir / "ours").string() +
                             " --identity server echo - --identity client - echo --identity limited - - >/dev/null";
    const std::string theirs = script + " create-keystore " + (dir / "theirs").string() +
                               " --identity client - echo >/dev/null";
    if (std::system(ours.c_str()) != 0 || std::system(theirs.c_str()) != 0) std::abort();
    return dir;
  }();
  return root;
}

std::shared_ptr<Participant> participant(int domain, const std::string& keystore, const std::string& identity,
                                         const std::string& profiles_file = "", const std::string& profile = "") {
  ParticipantOptions options;
  options.domain_id = domain;
  options.name = identity.empty() ? "unsecured" : identity;
  if (!keystore.empty()) options.security_directory = (keystores() / keystore).string();
  options.identity = identity;
  options.profiles_file = profiles_file;
  options.profile = profile;
  return std::make_shared<Participant>(options);
}

stap::msg::EchoReply echo(const stap::msg::EchoRequest& request) {
  stap::msg::EchoReply reply;
  reply.text(request.text());
  return reply;
}

stap::msg::EchoRequest request(const std::string& text) {
  stap::msg::EchoRequest message;
  message.text(text);
  return message;
}

// A call's timeout includes discovery and the security handshake (PKI-DH, permissions) of a new participant pair,
// which took over 3 s on the loaded 2-core machine; these tests are about who talks, not how fast.
CallOptions quick() {
  CallOptions options;
  options.timeout = 10000ms;
  return options;
}

TEST(Security, AuthenticatedAndPermittedParticipantsTalk) {
  auto server_side = participant(55, "ours", "server");
  Server server(server_side, "echo", echo);
  Client client(participant(55, "ours", "client"), "echo");
  const auto reply = client.call(request("secured"), quick());
  EXPECT_EQ(reply.status().code(), stap::msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.text(), "secured");
}

TEST(Security, ParticipantWithoutCredentialsSeesNothingAndIsNotHeard) {
  auto server_side = participant(56, "ours", "server");
  Server server(server_side, "echo", echo);
  Client secured(participant(56, "ours", "client"), "echo");
  ASSERT_EQ(secured.call(request("graph traffic"), quick()).status().code(), stap::msg::STATUS_OK);
  auto outsider = participant(56, "", "");
  Subscription<stap::msg::EchoReplyPubSubType> replies(outsider, reply_topic_name("echo"), QosPreset::kServices);
  Client intruder(outsider, "echo");
  EXPECT_FALSE(intruder.wait_for_server(2000ms)) << "an unsecured participant matched the secured service";
  ASSERT_EQ(secured.call(request("more graph traffic"), quick()).status().code(), stap::msg::STATUS_OK);
  EXPECT_EQ(intruder.call(request("let me in"), quick()).status().code(), stap::msg::STATUS_TIMEOUT);
  EXPECT_EQ(replies.matched(), 0);
  EXPECT_EQ(replies.received(), 0u);
  EXPECT_EQ(server.executed(), 2u) << "the intruder's request was executed";
}

TEST(Security, CertificateOfAnotherCaIsRefused) {
  auto server_side = participant(57, "ours", "server");
  Server server(server_side, "echo", echo);
  Client foreign(participant(57, "theirs", "client"), "echo");
  EXPECT_FALSE(foreign.wait_for_server(2000ms));
  EXPECT_EQ(foreign.call(request("signed elsewhere"), quick()).status().code(), stap::msg::STATUS_TIMEOUT);
  EXPECT_EQ(server.executed(), 0u);
}

TEST(Security, DeniedTopicCannotBePublished) {
  auto limited = participant(58, "ours", "limited");
  // Its permissions grant rt/stap/* only: the request writer of a service call is refused.
  EXPECT_THROW(Client(limited, "echo"), DdsError);
  EXPECT_NO_THROW(Publisher<stap::msg::EchoRequestPubSubType>(limited, "rt/stap/allowed", QosPreset::kEvents));
}

TEST(Security, MissingCredentialsAreAnErrorNamingTheFile) {
  ParticipantOptions options;
  options.domain_id = 58;
  options.name = "nobody";
  options.security_directory = (keystores() / "ours").string();
  try {
    Participant unknown(options);
    FAIL() << "a participant without an identity in the keystore started";
  } catch (const DdsError& error) {
    EXPECT_NE(std::string(error.what()).find("identities/nobody/cert.pem"), std::string::npos) << error.what();
  }
}

// Captures loopback UDP (tcpdump, UDP-only profile so nothing goes through shared memory) during one call.
std::string captured_call(int domain, const std::string& keystore, const std::string& marker) {
  const auto capture = keystores() / ("capture_" + std::to_string(domain) + ".pcap");
  const std::string start = "tcpdump -i lo -U -w " + capture.string() + " udp >/dev/null 2>&1 & echo $! > " +
                            capture.string() + ".pid";
  if (std::system(start.c_str()) != 0) return "";
  std::this_thread::sleep_for(1500ms);  // tcpdump is listening
  {
    auto server_side = participant(domain, keystore, keystore.empty() ? "" : "server", STAP_UDP_PROFILES, "stap_loopback_udp");
    Server server(server_side, "echo", echo);
    Client client(participant(domain, keystore, keystore.empty() ? "" : "client", STAP_UDP_PROFILES, "stap_loopback_udp"), "echo");
    EXPECT_EQ(client.call(request(marker), quick()).status().code(), stap::msg::STATUS_OK);
  }
  std::this_thread::sleep_for(500ms);
  std::system(("kill -INT $(cat " + capture.string() + ".pid); sleep 0.5").c_str());
  std::ifstream file(capture, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

TEST(Security, PayloadIsNotOnTheWireInPlainText) {
  if (std::system("command -v tcpdump >/dev/null") != 0) GTEST_SKIP() << "tcpdump is not installed";
  const std::string marker = "PLAINTEXT-MARKER-0123456789";
  // The control: unsecured, the marker is in the capture (so the capture sees the call).
  const std::string plain = captured_call(59, "", marker);
  ASSERT_NE(plain.find(marker), std::string::npos) << "the capture did not see the unsecured call";
  const std::string secured = captured_call(59, "ours", marker);
  EXPECT_GT(secured.size(), 1000u);
  EXPECT_EQ(secured.find(marker), std::string::npos) << "the secured payload crossed the wire in plain text";
}

}  // namespace
}  // namespace stap::dds
