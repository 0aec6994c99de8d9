#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <cmath>
#include <cstdio>
#include <future>
#include <mutex>
#include <optional>
#include <vector>
#include <thread>

#include "stap_dds/service_client.hpp"
#include "stap_dds/service_server.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_interfaces/msg/DiagnosticsPubSubTypes.h"
#include "test_support.hpp"

namespace stap::dds {
namespace {

using namespace testing;
using RequestPubSub = stap::msg::EchoRequestPubSubType;
using ReplyPubSub = stap::msg::EchoReplyPubSubType;
using Server = ServiceServer<RequestPubSub, ReplyPubSub>;
using Client = ServiceClient<RequestPubSub, ReplyPubSub>;

// An echo handler that validates like a real component and can be slowed down.
stap::msg::EchoReply echo(const stap::msg::EchoRequest& request) {
  if (request.text().empty()) throw ServiceError(stap::msg::STATUS_INVALID_ARGUMENT, "text must not be empty");
  for (double v : request.values()) {
    if (!std::isfinite(v)) throw ServiceError(stap::msg::STATUS_INVALID_ARGUMENT, "values must be finite");
  }
  if (request.payload().size() > 1024) throw std::invalid_argument("payload over 1024 bytes");
  if (request.text() == "crash") throw std::runtime_error("handler bug");
  if (request.delay_s() > 0) std::this_thread::sleep_for(std::chrono::duration<double>(request.delay_s()));
  stap::msg::EchoReply reply;
  reply.text(request.text());
  reply.values(request.values());
  return reply;
}

stap::msg::EchoRequest text_request(const std::string& text, double delay = 0) {
  stap::msg::EchoRequest request;
  request.text(text);
  request.delay_s(delay);
  return request;
}

TEST(Service, CallGetsItsReply) {
  auto participant = make_participant(20);
  Server server(participant, "echo", echo);
  Client client(participant, "echo");
  const auto reply = client.call(text_request("hello"));
  EXPECT_EQ(reply.status().code(), stap::msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.text(), "hello");
  EXPECT_EQ(reply.header().client_id(), client.client_id());
  EXPECT_EQ(server.executed(), 1u);
}

TEST(Service, ConcurrentClientsEachGetOnlyTheirOwnReplies) {
  auto server_participant = make_participant(21, "server");
  Server server(server_participant, "echo", echo);
  auto participant_a = make_participant(21, "a");
  auto participant_b = make_participant(21, "b");
  Client client_a(participant_a, "echo");
  Client client_b(participant_b, "echo");
  auto run = [](Client& client, const std::string& prefix) {
    int correct = 0;
    for (int i = 0; i < 20; ++i) {
      const std::string text = prefix + std::to_string(i);
      const auto reply = client.call(text_request(text), CallOptions{10s, 1s});
      correct += reply.status().code() == stap::msg::STATUS_OK && reply.text() == text;
    }
    return correct;
  };
  auto a1 = std::async(std::launch::async, run, std::ref(client_a), "a1-");
  auto a2 = std::async(std::launch::async, run, std::ref(client_a), "a2-");
  auto b = std::async(std::launch::async, run, std::ref(client_b), "b-");
  EXPECT_EQ(a1.get(), 20);
  EXPECT_EQ(a2.get(), 20);
  EXPECT_EQ(b.get(), 20);
  EXPECT_EQ(server.executed(), 60u);
}

TEST(Service, CallWithoutServerTimesOut) {
  auto participant = make_participant(22);
  Client client(participant, "nobody_home");
  const auto start = std::chrono::steady_clock::now();
  const auto reply = client.call(text_request("hello"), CallOptions{500ms, 100ms});
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(reply.status().code(), stap::msg::STATUS_TIMEOUT);
  EXPECT_NE(reply.status().message().find("nobody_home"), std::string::npos);
  EXPECT_GE(elapsed, 450ms);
  EXPECT_LT(elapsed, 5s);
}

TEST(Service, RestartedServerServesTheNextCall) {
  auto client_participant = make_participant(23, "client");
  Client client(client_participant, "echo");
  {
    auto server_participant = make_participant(23, "server1");
    Server server(server_participant, "echo", echo);
    EXPECT_EQ(client.call(text_request("first")).text(), "first");
  }
  // The first server is gone: a call now fails quickly (UNAVAILABLE: the client saw it leave), then a new
  // server takes over.
  const auto between = client.call(text_request("between"), CallOptions{300ms, 100ms});
  EXPECT_EQ(between.status().code(), stap::msg::STATUS_UNAVAILABLE) << between.status().message();
  auto server_participant = make_participant(23, "server2");
  Server server(server_participant, "echo", echo);
  const auto reply = client.call(text_request("second"), CallOptions{10s, 500ms});
  EXPECT_EQ(reply.status().code(), stap::msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.text(), "second");
}

TEST(Service, ResentRequestIsExecutedOnce) {
  auto participant = make_participant(24);
  Server server(participant, "echo", echo);
  // A hand-made client: the same header written several times, as a lossy or impatient client would.
  Publisher<RequestPubSub> requests(participant, request_topic_name("echo"), QosPreset::kServices);
  Subscription<ReplyPubSub> replies(participant, reply_topic_name("echo"), QosPreset::kServices);
  ASSERT_TRUE(requests.wait_for_subscribers(1, 10s));
  ASSERT_TRUE(replies.wait_for_publishers(1, 10s));
  auto request = text_request("once", 0.3);
  request.header().client_id("raw-client");
  request.header().sequence_number(1);
  ASSERT_TRUE(requests.publish(request));
  std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(requests.publish(request));  // while in flight: ignored
  ASSERT_TRUE(replies.wait_for_samples(1, 10s));
  ASSERT_TRUE(requests.publish(request));  // after the answer: answered again from the cache
  ASSERT_TRUE(replies.wait_for_samples(2, 10s));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(server.executed(), 1u);
  EXPECT_EQ(replies.received(), 2u);
  EXPECT_EQ(replies.latest()->text(), "once");
}

TEST(Service, MalformedRequestsAreRejectedAndTheServerKeepsServing) {
  auto participant = make_participant(25);
  Server server(participant, "echo", echo);
  Client client(participant, "echo");
  EXPECT_EQ(client.call(text_request("")).status().code(), stap::msg::STATUS_INVALID_ARGUMENT);
  auto nan_request = text_request("nan");
  nan_request.values({1.0, std::nan("")});
  const auto nan_reply = client.call(nan_request);
  EXPECT_EQ(nan_reply.status().code(), stap::msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(nan_reply.status().message().find("finite"), std::string::npos);
  auto big = text_request("big");
  big.payload(std::vector<uint8_t>(4096, 7));
  EXPECT_EQ(client.call(big).status().code(), stap::msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(client.call(text_request("fine")).status().code(), stap::msg::STATUS_OK);
}

TEST(Service, ThrowingHandlerAnswersInternalAndKeepsServing) {
  auto participant = make_participant(26);
  Server server(participant, "echo", echo);
  Client client(participant, "echo");
  const auto reply = client.call(text_request("crash"));
  EXPECT_EQ(reply.status().code(), stap::msg::STATUS_INTERNAL);
  EXPECT_NE(reply.status().message().find("handler bug"), std::string::npos);
  EXPECT_EQ(client.call(text_request("after")).text(), "after");
}

TEST(Service, BusyServerCanRejectInsteadOfQueueing) {
  auto participant = make_participant(27);
  ServiceOptions options;
  options.reject_while_busy = true;
  Server server(participant, "echo", echo, options);
  Client slow_client(participant, "echo");
  Client second_client(participant, "echo");
  ASSERT_TRUE(second_client.wait_for_server(10s));
  auto slow = std::async(std::launch::async, [&] { return slow_client.call(text_request("slow", 1.0), {10s, 0ms}); });
  std::this_thread::sleep_for(300ms);
  const auto rejected = second_client.call(text_request("second"), {10s, 0ms});
  EXPECT_EQ(rejected.status().code(), stap::msg::STATUS_FAILED_PRECONDITION);
  EXPECT_EQ(slow.get().status().code(), stap::msg::STATUS_OK);
  EXPECT_EQ(server.executed(), 1u);
}

// Refusals of the server's moment are not cached: the same header sent again once the server is free runs.
TEST(Service, BusyRefusalIsNotCachedSoAResendLaterRuns) {
  auto participant = make_participant(31);
  ServiceOptions options;
  options.reject_while_busy = true;
  Server server(participant, "echo", echo, options);
  Client slow_client(participant, "echo");
  // A hand-made client, so that the very same header can be sent twice.
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<stap::msg::EchoReply> mine;
  Publisher<RequestPubSub> requests(participant, request_topic_name("echo"), QosPreset::kServices);
  Subscription<ReplyPubSub> replies(participant, reply_topic_name("echo"), QosPreset::kServices,
                                    [&](const stap::msg::EchoReply& reply) {
                                      if (reply.header().client_id() != "raw-client") return;
                                      std::lock_guard<std::mutex> lock(mutex);
                                      mine.push_back(reply);
                                      arrived.notify_all();
                                    });
  // The n-th reply to the hand-made client (from 1), once it came.
  const auto reply_number = [&](std::size_t n) -> std::optional<stap::msg::EchoReply> {
    std::unique_lock<std::mutex> lock(mutex);
    if (!arrived.wait_for(lock, 10s, [&] { return mine.size() >= n; })) return std::nullopt;
    return mine[n - 1];
  };
  ASSERT_TRUE(requests.wait_for_subscribers(1, 10s));
  ASSERT_TRUE(replies.wait_for_publishers(1, 10s));
  ASSERT_TRUE(slow_client.wait_for_server(10s));
  auto slow = std::async(std::launch::async, [&] { return slow_client.call(text_request("slow", 0.8), {10s, 0ms}); });
  std::this_thread::sleep_for(300ms);
  auto request = text_request("later");
  request.header().client_id("raw-client");
  request.header().sequence_number(1);
  ASSERT_TRUE(requests.publish(request));
  const auto refused = reply_number(1);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status().code(), stap::msg::STATUS_FAILED_PRECONDITION) << refused->status().message();
  EXPECT_EQ(slow.get().status().code(), stap::msg::STATUS_OK);
  ASSERT_TRUE(requests.publish(request));  // the same header, now that the server is free
  const auto served = reply_number(2);
  ASSERT_TRUE(served);
  EXPECT_EQ(served->status().code(), stap::msg::STATUS_OK) << served->status().message();
  EXPECT_EQ(served->text(), "later");
  EXPECT_EQ(server.executed(), 2u);
}

// The intake sees a request as it arrives, while another still runs, and may answer it without queueing it.
TEST(Service, IntakeSeesQueuedRequestsAndMayAnswerThem) {
  auto participant = make_participant(32);
  std::mutex mutex;
  std::vector<std::string> seen;
  Server server(participant, "echo", echo, {}, [&](const stap::msg::EchoRequest& request) {
    std::lock_guard<std::mutex> lock(mutex);
    seen.push_back(request.text());
    std::optional<stap::msg::EchoReply> answer;
    if (request.text() == "known") {
      answer.emplace();
      answer->text("from the intake");
    }
    return answer;
  });
  Client slow_client(participant, "echo");
  Client client(participant, "echo");
  ASSERT_TRUE(client.wait_for_server(10s));
  auto slow = std::async(std::launch::async, [&] { return slow_client.call(text_request("slow", 1.0), {10s, 0ms}); });
  std::this_thread::sleep_for(300ms);
  auto queued = std::async(std::launch::async, [&] { return client.call(text_request("queued"), {10s, 0ms}); });
  std::this_thread::sleep_for(300ms);
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(seen, (std::vector<std::string>{"slow", "queued"}));  // "queued" waits behind "slow", already seen
  }
  EXPECT_EQ(server.executed(), 0u);  // "slow" is still running
  // A participant of its own: the reply gate waits for a reader of the requester's participant, and a new
  // client in a participant whose readers are already matched could be answered before its own reader is.
  Client third(make_participant(32, "third"), "echo");
  const auto known = third.call(text_request("known"), {10s, 1s});  // answered while "slow" runs
  EXPECT_EQ(known.status().code(), stap::msg::STATUS_OK);
  EXPECT_EQ(known.text(), "from the intake");
  EXPECT_EQ(known.header().client_id(), third.client_id());
  EXPECT_EQ(slow.get().text(), "slow");
  EXPECT_EQ(queued.get().text(), "queued");
  EXPECT_EQ(server.executed(), 2u);
}

// A requester made of a bare request writer and reply reader, so that the test can delete its reply reader
// alone, as a dying process's would go.
struct BareRequester {
  BareRequester(std::shared_ptr<Participant> participant, const std::string& client_id)
      : client_id(client_id),
        requests(participant, request_topic_name("echo"), QosPreset::kServices),
        replies(std::make_unique<Subscription<ReplyPubSub>>(
            participant, reply_topic_name("echo"), QosPreset::kServices, [this](const stap::msg::EchoReply& reply) {
              if (reply.header().client_id() == this->client_id && reply.text() == "ping") pinged = true;
            })) {}
  bool send(const std::string& text, double delay, bool resend = false) {
    auto request = text_request(text, delay);
    request.header().client_id(client_id);
    if (!resend) ++sequence_number;
    request.header().sequence_number(sequence_number);
    return requests.publish(request);
  }
  // A first exchange: its reply proves that the server's reply writer has matched this reader too (matching
  // is not symmetric in time), so the reader's departure later is one the server can see. The ping is resent
  // each second, as a client would: a sample written before the server's reader matched the writer can be lost.
  bool exchange_once() {
    if (!requests.wait_for_subscribers(1, 10s) || !replies->wait_for_publishers(1, 10s)) return false;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    for (bool resend = false; std::chrono::steady_clock::now() < deadline; resend = true) {
      if (!send("ping", 0, resend)) return false;
      for (int i = 0; i < 100 && !pinged; ++i) std::this_thread::sleep_for(10ms);
      if (pinged) return true;
    }
    return false;
  }
  std::string client_id;
  uint64_t sequence_number = 0;
  std::atomic<bool> pinged{false};
  Publisher<RequestPubSub> requests;
  std::unique_ptr<Subscription<ReplyPubSub>> replies;
};

// Waits up to 3 s for `count` reports; @returns the seconds it waited.
double wait_for_reports(const std::atomic<int>& reports, int count) {
  const auto start = std::chrono::steady_clock::now();
  while (reports.load() < count && std::chrono::steady_clock::now() < start + 3s) {
    std::this_thread::sleep_for(10ms);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A requester whose reply reader leaves while its request runs is reported (planner_server cancels then); one
// that stays is not.
TEST(Service, RequesterThatLeavesMidRequestIsReported) {
  auto server_participant = make_participant(33, "server");
  std::atomic<int> left{0};
  Server server(server_participant, "echo", echo);
  server.on_requester_left([&] { ++left; });
  auto requester = make_participant(33, "requester");
  Client staying(requester, "echo");
  ASSERT_EQ(staying.call(text_request("stays", 0.3), {10s, 0ms}).text(), "stays");
  EXPECT_EQ(left.load(), 0);

  BareRequester leaving(make_participant(33, "leaving"), "leaving-client");
  ASSERT_TRUE(leaving.exchange_once());
  ASSERT_TRUE(leaving.send("abandoned", 4.0));
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!server.busy() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(server.busy());
  leaving.replies.reset();  // the requester's only reply reader goes
  std::printf("requester's departure reported after %.2f s\n", wait_for_reports(left, 1));
  EXPECT_EQ(left.load(), 1);
  EXPECT_TRUE(server.busy());  // reported while the request still ran
}

// A requester that leaves while its request waits behind another is reported when that request starts, and
// the handler can see it then (planner_server clears its cancel flag on entry, so it asks after the clear).
TEST(Service, RequesterThatLeavesWhileQueuedIsReportedWhenItsRequestStarts) {
  auto server_participant = make_participant(34, "server");
  std::atomic<int> left{0};
  std::mutex mutex;
  std::vector<std::pair<std::string, bool>> seen;  // request text, whether its requester had left
  Server* server_of_handler = nullptr;
  Server server(server_participant, "echo", [&](const stap::msg::EchoRequest& request) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      seen.emplace_back(request.text(), server_of_handler->executing_requester_left());
    }
    return echo(request);
  });
  server_of_handler = &server;
  server.on_requester_left([&] { ++left; });
  Client blocker(make_participant(34, "blocker"), "echo");
  BareRequester leaving(make_participant(34, "leaving"), "leaving-client");
  ASSERT_TRUE(leaving.exchange_once()) << "requests executed: " << server.executed();
  ASSERT_TRUE(blocker.wait_for_server(10s));
  auto blocking = std::async(std::launch::async, [&] { return blocker.call(text_request("blocks", 1.5), {10s, 0ms}); });
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!server.busy() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(leaving.send("queued", 0.1));
  std::this_thread::sleep_for(300ms);  // "queued" waits behind "blocks"
  leaving.replies.reset();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(left.load(), 0);  // not reported while it only waits
  EXPECT_EQ(blocking.get().text(), "blocks");
  wait_for_reports(left, 1);
  EXPECT_EQ(left.load(), 1);
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (server.executed() < 3 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
  std::lock_guard<std::mutex> lock(mutex);
  const std::vector<std::pair<std::string, bool>> expected{{"ping", false}, {"blocks", false}, {"queued", true}};
  EXPECT_EQ(seen, expected);
}

}  // namespace
}  // namespace stap::dds
