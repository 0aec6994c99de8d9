#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/DiagnosticsPubSubTypes.h"
#include "test_support.hpp"

// How a component's services answer before it is active: UNAVAILABLE while it is starting, FAILED_PRECONDITION
// once it was taken out of service, and neither answer is cached, so a resend of the same header runs once the
// component is active. Domains 157-158 (159: the system test resend_while_starting).

namespace stap::dds {
namespace {

using namespace testing;
namespace msg = stap::msg;
using RequestPubSub = msg::EchoRequestPubSubType;
using ReplyPubSub = msg::EchoReplyPubSubType;

// A component whose echo service exists from construction (so it can be called before configure); on_configure
// can fail, or wait until the test lets it go on.
class Gate : public Component {
 public:
  explicit Gate(int domain, const std::string& name = "gate") : Component("test::Gate", options(domain, name)) {
    echo_ = create_service<RequestPubSub, ReplyPubSub>(this->name() + "/echo", [this](const msg::EchoRequest& r) {
      ++handled;
      msg::EchoReply reply;
      reply.text(r.text());
      return reply;
    });
  }
  ~Gate() override { shut_down(); }

  std::atomic<int> handled{0};
  bool fail_configure = false;
  int configures = 0;
  std::promise<void> configure_entered;  // set by the first on_configure
  std::shared_future<void> configure_may_finish;  // invalid: on_configure does not wait

 protected:
  TransitionResult on_configure() override {
    if (configures++ == 0) configure_entered.set_value();
    if (configure_may_finish.valid()) configure_may_finish.wait();
    return fail_configure ? TransitionResult::failure("no hardware") : TransitionResult::ok();
  }

 private:
  static ComponentOptions options(int domain, const std::string& name) {
    ComponentOptions o;
    o.name = name;
    o.participant_options.domain_id = domain;
    return o;
  }
  std::unique_ptr<ServiceServer<RequestPubSub, ReplyPubSub>> echo_;
};

// Sends requests with headers it chooses (ServiceClient numbers every call itself, so it cannot resend an old
// header after its call returned) and waits for the next reply to that header.
class RawCaller {
 public:
  RawCaller(int domain, const std::string& service)
      : participant_(make_participant(domain, "raw_caller")),
        replies_(participant_, reply_topic_name(service), QosPreset::kServices,
                 [this](const msg::EchoReply& reply) {
                   if (reply.header().client_id() != kClient) return;  // the gate's primer has an empty header
                   std::lock_guard<std::mutex> lock(mutex_);
                   received_.push_back(reply);
                   arrived_.notify_all();
                 }),
        requests_(participant_, request_topic_name(service), QosPreset::kServices) {
    EXPECT_TRUE(requests_.wait_for_subscribers(1, 10s));
    EXPECT_TRUE(replies_.wait_for_publishers(1, 10s));
  }

  msg::EchoReply ask(uint64_t sequence_number, const std::string& text) {
    msg::EchoRequest request;
    request.header().client_id(kClient);
    request.header().sequence_number(sequence_number);
    request.text(text);
    std::unique_lock<std::mutex> lock(mutex_);
    const std::size_t before = received_.size();
    lock.unlock();
    EXPECT_TRUE(requests_.publish(request));
    lock.lock();
    auto answered = [&] {
      for (std::size_t i = before; i < received_.size(); ++i) {
        if (received_[i].header().sequence_number() == sequence_number) return true;
      }
      return false;
    };
    if (!arrived_.wait_for(lock, 10s, answered)) {
      ADD_FAILURE() << "no reply to #" << sequence_number;
      return {};
    }
    for (std::size_t i = before; i < received_.size(); ++i) {
      if (received_[i].header().sequence_number() == sequence_number) return received_[i];
    }
    return {};
  }

 private:
  static constexpr const char* kClient = "raw-client";
  std::shared_ptr<Participant> participant_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<msg::EchoReply> received_;
  Subscription<ReplyPubSub> replies_;
  Publisher<RequestPubSub> requests_;
};

bool contains(const msg::EchoReply& reply, const std::string& text) {
  return reply.status().message().find(text) != std::string::npos;
}

TEST(ComponentStarting, StartingAnswersUnavailableUncachedAndTheResendRunsOnceActive) {
  Gate gate(157);
  RawCaller caller(157, "gate/echo");
  EXPECT_TRUE(gate.starting());

  auto reply = caller.ask(1, "first");
  EXPECT_EQ(reply.status().code(), msg::STATUS_UNAVAILABLE) << reply.status().message();
  EXPECT_TRUE(contains(reply, "component 'gate' is starting (state: unconfigured); retry when it is active"))
      << reply.status().message();

  // While on_configure runs.
  std::promise<void> release;
  gate.configure_may_finish = release.get_future().share();
  std::thread configure([&] { EXPECT_TRUE(gate.change_state(msg::TRANSITION_CONFIGURE).success); });
  gate.configure_entered.get_future().wait();
  reply = caller.ask(2, "while configuring");
  EXPECT_EQ(reply.status().code(), msg::STATUS_UNAVAILABLE) << reply.status().message();
  EXPECT_TRUE(contains(reply, "(state: unconfigured, configuring)")) << reply.status().message();
  release.set_value();
  configure.join();
  ASSERT_EQ(gate.state(), msg::LIFECYCLE_INACTIVE);
  EXPECT_TRUE(gate.starting());

  // The resend of #1 is refused anew (this state, not the cached first answer).
  reply = caller.ask(1, "first");
  EXPECT_EQ(reply.status().code(), msg::STATUS_UNAVAILABLE) << reply.status().message();
  EXPECT_TRUE(contains(reply, "is starting (state: inactive)")) << reply.status().message();
  EXPECT_EQ(gate.handled.load(), 0);

  ASSERT_TRUE(gate.change_state(msg::TRANSITION_ACTIVATE).success);
  EXPECT_FALSE(gate.starting());
  reply = caller.ask(1, "first");
  EXPECT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.text(), "first");
  EXPECT_EQ(gate.handled.load(), 1);
  // An executed reply is still cached: the next resend of #1 does not run it again.
  reply = caller.ask(1, "first");
  EXPECT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(gate.handled.load(), 1);
  EXPECT_EQ(caller.ask(2, "while configuring").text(), "while configuring");
  EXPECT_EQ(gate.handled.load(), 2);
}

TEST(ComponentStarting, TakenOutOfServiceAnswersFailedPreconditionUncached) {
  Gate gate(158);
  gate.bring_up();
  RawCaller caller(158, "gate/echo");
  ASSERT_TRUE(gate.change_state(msg::TRANSITION_DEACTIVATE).success);
  auto reply = caller.ask(1, "one");
  EXPECT_EQ(reply.status().code(), msg::STATUS_FAILED_PRECONDITION) << reply.status().message();
  EXPECT_TRUE(contains(reply, "component 'gate' is not active (state: inactive)")) << reply.status().message();

  // Configured again after a cleanup: still not "starting", it was active once.
  ASSERT_TRUE(gate.change_state(msg::TRANSITION_CLEANUP).success);
  reply = caller.ask(2, "two");
  EXPECT_EQ(reply.status().code(), msg::STATUS_FAILED_PRECONDITION) << reply.status().message();
  EXPECT_TRUE(contains(reply, "(state: unconfigured)")) << reply.status().message();
  ASSERT_TRUE(gate.change_state(msg::TRANSITION_CONFIGURE).success);
  EXPECT_FALSE(gate.starting());
  EXPECT_EQ(caller.ask(3, "three").status().code(), msg::STATUS_FAILED_PRECONDITION);

  ASSERT_TRUE(gate.change_state(msg::TRANSITION_ACTIVATE).success);
  reply = caller.ask(1, "one");  // the resend of #1 runs now
  EXPECT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.text(), "one");
  EXPECT_EQ(gate.handled.load(), 1);
}

TEST(ComponentStarting, AFailedConfigureOrACleanupEndsStartingARefusedTransitionDoesNot) {
  {
    Gate gate(157, "refused");  // names of its own: shares domain 157 with the first test
    EXPECT_FALSE(gate.change_state(msg::TRANSITION_ACTIVATE).success);  // invalid while unconfigured: nothing ran
    EXPECT_TRUE(gate.starting());
    ASSERT_TRUE(gate.change_state(msg::TRANSITION_CONFIGURE).success);
    ASSERT_TRUE(gate.change_state(msg::TRANSITION_CLEANUP).success);  // deliberate, before any activation
    EXPECT_FALSE(gate.starting());
  }
  Gate gate(157, "broken");
  gate.fail_configure = true;
  RawCaller caller(157, "broken/echo");
  EXPECT_FALSE(gate.change_state(msg::TRANSITION_CONFIGURE).success);
  EXPECT_FALSE(gate.starting());
  const auto reply = caller.ask(1, "x");
  EXPECT_EQ(reply.status().code(), msg::STATUS_FAILED_PRECONDITION) << reply.status().message();
  EXPECT_TRUE(contains(reply, "component 'broken' is not active (state: unconfigured)")) << reply.status().message();
}

}  // namespace
}  // namespace stap::dds
