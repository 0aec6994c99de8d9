// A server that dies while a client waits: the call ends UNAVAILABLE within the discovery lease of its
// participant (config/dds/loopback.xml: 3 s), never the call timeout; a later call fails fast until a server is back, then is served. The SIGKILL case runs the
// server in a child process (this binary, re-executed into the disabled test ServiceDeath.DISABLED_ChildServer).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include "stap_dds/service_client.hpp"
#include "stap_dds/service_server.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_interfaces/msg/DiagnosticsPubSubTypes.h"
#include "test_support.hpp"

extern char** environ;

namespace stap::dds {
namespace {

using namespace testing;
using RequestPubSub = stap::msg::EchoRequestPubSubType;
using ReplyPubSub = stap::msg::EchoReplyPubSubType;
using Server = ServiceServer<RequestPubSub, ReplyPubSub>;
using Client = ServiceClient<RequestPubSub, ReplyPubSub>;
using Clock = std::chrono::steady_clock;

stap::msg::EchoReply slow_echo(const stap::msg::EchoRequest& request) {
  std::this_thread::sleep_for(std::chrono::duration<double>(request.delay_s()));
  stap::msg::EchoReply reply;
  reply.text(request.text());
  return reply;
}

stap::msg::EchoRequest request(const std::string& text, double delay_s) {
  stap::msg::EchoRequest r;
  r.text(text);
  r.delay_s(delay_s);
  return r;
}

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// A server process: this test binary running only DISABLED_ChildServer, on the domain given.
pid_t spawn_server(int domain) {
  const std::string filter = "--gtest_filter=ServiceDeath.DISABLED_ChildServer";
  std::vector<std::string> args = {"/proc/self/exe", filter, "--gtest_also_run_disabled_tests"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  setenv("STAP_TEST_CHILD_SERVER_DOMAIN", std::to_string(domain).c_str(), 1);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ);
  unsetenv("STAP_TEST_CHILD_SERVER_DOMAIN");
  return rc == 0 ? pid : -1;
}

void kill_and_reap(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
}

TEST(ServiceDeath, DISABLED_ChildServer) {
  const char* domain = std::getenv("STAP_TEST_CHILD_SERVER_DOMAIN");
  if (domain == nullptr) GTEST_SKIP() << "runs only as the child of ServerKilledMidCall";
  auto participant = make_participant(std::atoi(domain), "child_server");
  Server server(participant, "echo", slow_echo);
  std::this_thread::sleep_for(60s);  // until the parent kills it
}

// The whole stack of a SIGKILL: no goodbye on the wire, only the participant's lease running out.
TEST(ServiceDeath, ServerKilledMidCallIsUnavailableWithinTheLease) {
  auto participant = make_participant(28, "client");
  Client client(participant, "echo");
  const pid_t first = spawn_server(28);
  ASSERT_GT(first, 0);
  ASSERT_TRUE(client.wait_for_server(20s));
  EXPECT_EQ(client.call(request("warm", 0), CallOptions{20s, 1s}).status().code(), stap::msg::STATUS_OK);

  // A client made while the server runs (as the executive makes its sim_server clients per solve).
  Client late(participant, "echo");
  ASSERT_TRUE(late.wait_for_server(20s));
  auto pending = std::async(std::launch::async, [&] { return late.call(request("slow", 30), CallOptions{60s, 1s}); });
  std::this_thread::sleep_for(500ms);
  const auto killed = Clock::now();
  kill_and_reap(first);
  const auto reply = pending.get();
  const double noticed = seconds_since(killed);
  EXPECT_EQ(reply.status().code(), stap::msg::STATUS_UNAVAILABLE) << reply.status().message();
  EXPECT_NE(reply.status().message().find("'echo'"), std::string::npos) << reply.status().message();
  EXPECT_LT(noticed, 4.0) << "the death was noticed after " << noticed << " s";
  std::printf("killed server noticed after %.2f s: %s\n", noticed, reply.status().message().c_str());

  // Dead and not restarted: the next call is answered UNAVAILABLE after a short rediscovery wait.
  const auto again = Clock::now();
  const auto dead = client.call(request("dead", 0), CallOptions{60s, 1s});
  EXPECT_EQ(dead.status().code(), stap::msg::STATUS_UNAVAILABLE) << dead.status().message();
  EXPECT_LT(seconds_since(again), 5.0);
  // So is a client made after the death on the same participant (the executive makes one per solve).
  Client fresh(participant, "echo");
  const auto fresh_start = Clock::now();
  EXPECT_EQ(fresh.call(request("fresh", 0), CallOptions{60s, 1s}).status().code(), stap::msg::STATUS_UNAVAILABLE);
  EXPECT_LT(seconds_since(fresh_start), 5.0);

  // A restarted server serves the next call.
  const pid_t second = spawn_server(28);
  ASSERT_GT(second, 0);
  ASSERT_TRUE(client.wait_for_server(20s));
  const auto served = client.call(request("back", 0), CallOptions{20s, 1s});
  EXPECT_EQ(served.status().code(), stap::msg::STATUS_OK) << served.status().message();
  EXPECT_EQ(served.text(), "back");
  kill_and_reap(second);
}

// A server whose participant is deleted mid-call (an orderly exit that drops the request): UNAVAILABLE at once.
TEST(ServiceDeath, ServerParticipantDeletedMidCallIsUnavailableAtOnce) {
  auto client_participant = make_participant(29, "client");
  Client client(client_participant, "echo");
  // A hand-made server that takes the request and never answers, so that it can vanish mid-call.
  auto server_participant = make_participant(29, "server");
  auto requests = std::make_unique<Subscription<RequestPubSub>>(server_participant, request_topic_name("echo"),
                                                                 QosPreset::kServices);
  auto replies =
      std::make_unique<Publisher<ReplyPubSub>>(server_participant, reply_topic_name("echo"), QosPreset::kServices);
  ASSERT_TRUE(client.wait_for_server(10s));
  auto pending = std::async(std::launch::async, [&] { return client.call(request("lost", 0), CallOptions{60s, 1s}); });
  ASSERT_TRUE(requests->wait_for_samples(1, 10s));
  const auto deleted = Clock::now();
  replies.reset();
  requests.reset();
  server_participant.reset();
  const auto reply = pending.get();
  EXPECT_EQ(reply.status().code(), stap::msg::STATUS_UNAVAILABLE) << reply.status().message();
  EXPECT_LT(seconds_since(deleted), 2.0);
}

// The lease is renewed by the participant, not by replies: a handler busy for longer than the lease is not taken
// for dead, whether the server shares the client's participant or not.
TEST(ServiceDeath, SlowHandlerLongerThanTheLeaseIsNotTakenForDead) {
  auto shared = make_participant(30, "shared");
  Server local_server(shared, "echo_local", slow_echo);
  Client local_client(shared, "echo_local");
  auto server_participant = make_participant(30, "server");
  Server remote_server(server_participant, "echo_remote", slow_echo);
  Client remote_client(shared, "echo_remote");
  const double delay = 4.5;  // the lease of config/dds/loopback.xml (3 s) and then some
  auto local = std::async(std::launch::async, [&] { return local_client.call(request("l", delay), CallOptions{30s, 1s}); });
  auto remote = std::async(std::launch::async, [&] { return remote_client.call(request("r", delay), CallOptions{30s, 1s}); });
  const auto l = local.get();
  const auto r = remote.get();
  EXPECT_EQ(l.status().code(), stap::msg::STATUS_OK) << l.status().message();
  EXPECT_EQ(r.status().code(), stap::msg::STATUS_OK) << r.status().message();
}

}  // namespace
}  // namespace stap::dds
