#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/DiagnosticsPubSubTypes.h"
#include "test_support.hpp"

namespace stap::dds {
namespace {

using namespace testing;
namespace msg = stap::msg;

struct CounterConfig {
  int max_items = 10;
  std::string mode = "fast";
  double gain = 1.0;
  template <class Archive>
  void serialize(Archive& a) {
    a.field("max_items", max_items, "items kept", stap::config::Range{1, 100});
    a.field("mode", mode, "speed", stap::config::Choices{"fast", "slow"});
    a.field("gain", gain, "scale");
  }
};

class Counter : public Component {
 public:
  explicit Counter(ComponentOptions options) : Component("test::Counter", std::move(options)) {
    declare_parameters(&config_, ParameterSet::Validator<CounterConfig>([](const CounterConfig& c) {
      return c.mode == "slow" && c.max_items > 50 ? std::string("slow mode allows at most 50 items") : std::string();
    }));
  }
  CounterConfig config() const { return parameters_copy(config_); }
  int configured = 0;

 protected:
  TransitionResult on_configure() override {
    ++configured;
    echo_ = create_service<msg::EchoRequestPubSubType, msg::EchoReplyPubSubType>(
        name() + "/echo", [](const msg::EchoRequest& request) {
          msg::EchoReply reply;
          reply.text(request.text());
          return reply;
        });
    return TransitionResult::ok();
  }
  TransitionResult on_cleanup() override {
    echo_.reset();
    return TransitionResult::ok();
  }

 private:
  CounterConfig config_;
  std::unique_ptr<ServiceServer<msg::EchoRequestPubSubType, msg::EchoReplyPubSubType>> echo_;
};

ComponentOptions options_for(int domain, const std::string& parameter_file = "") {
  ComponentOptions options;
  options.name = "counter";
  options.parameter_file = parameter_file;
  options.participant_options.domain_id = domain;
  return options;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

template <class RequestPubSub, class ReplyPubSub>
typename ReplyPubSub::type call(std::shared_ptr<Participant> p, const std::string& service,
                                typename RequestPubSub::type request) {
  ServiceClient<RequestPubSub, ReplyPubSub> client(p, service);
  return client.call(request, CallOptions{10s, 500ms});
}

TEST(Component, LifecycleThroughItsServices) {
  Counter counter(options_for(40));
  auto tool = make_participant(40, "tool");
  auto change = [&](msg::LifecycleTransition transition) {
    msg::ChangeLifecycleStateRequest request;
    request.transition(transition);
    return call<msg::ChangeLifecycleStateRequestPubSubType, msg::ChangeLifecycleStateReplyPubSubType>(
        tool, "counter/change_state", request);
  };
  EXPECT_EQ(counter.state(), msg::LIFECYCLE_UNCONFIGURED);
  auto invalid = change(msg::TRANSITION_ACTIVATE);
  EXPECT_EQ(invalid.status().code(), msg::STATUS_FAILED_PRECONDITION);
  EXPECT_NE(invalid.status().message().find("unconfigured"), std::string::npos);

  EXPECT_EQ(change(msg::TRANSITION_CONFIGURE).state(), msg::LIFECYCLE_INACTIVE);
  msg::EchoRequest echo;
  echo.text("hi");
  // Configured but not active yet: its own service refuses, retryably (test_component_starting.cpp has more).
  EXPECT_EQ((call<msg::EchoRequestPubSubType, msg::EchoReplyPubSubType>(tool, "counter/echo", echo).status().code()),
            msg::STATUS_UNAVAILABLE);
  EXPECT_EQ(change(msg::TRANSITION_ACTIVATE).state(), msg::LIFECYCLE_ACTIVE);
  EXPECT_EQ((call<msg::EchoRequestPubSubType, msg::EchoReplyPubSubType>(tool, "counter/echo", echo).text()), "hi");

  const auto state = call<msg::GetLifecycleStateRequestPubSubType, msg::GetLifecycleStateReplyPubSubType>(
      tool, "counter/get_state", msg::GetLifecycleStateRequest());
  EXPECT_EQ(state.state(), msg::LIFECYCLE_ACTIVE);
  EXPECT_EQ(change(msg::TRANSITION_DEACTIVATE).state(), msg::LIFECYCLE_INACTIVE);
  EXPECT_EQ(change(msg::TRANSITION_CLEANUP).state(), msg::LIFECYCLE_UNCONFIGURED);
  EXPECT_EQ(change(msg::TRANSITION_CONFIGURE).state(), msg::LIFECYCLE_INACTIVE);
  EXPECT_EQ(counter.configured, 2);
  counter.shut_down();
  EXPECT_EQ(counter.state(), msg::LIFECYCLE_FINALIZED);
}

TEST(Component, HeartbeatIsLatchedWithTheState) {
  Counter counter(options_for(41));
  counter.bring_up();
  auto tool = make_participant(41, "tool");
  Subscription<msg::ComponentStatusPubSubType> status(tool, component_status_topic(), QosPreset::kLatchedState);
  ASSERT_TRUE(status.wait_for_samples(1, 10s));
  const auto latest = status.latest();
  EXPECT_EQ(latest->name(), "counter");
  EXPECT_EQ(latest->type(), "test::Counter");
  EXPECT_EQ(latest->state(), msg::LIFECYCLE_ACTIVE);
  EXPECT_GT(latest->pid(), 0);
  // The heartbeat repeats (about once a second).
  EXPECT_TRUE(status.wait_for_samples(2, 5s));
  counter.shut_down();
}

TEST(Component, ParameterFileValuesApplyAndBadOnesAreNamed) {
  const auto good = write_file("good.yaml", "/**:\n  parameters: {gain: 2.0}\ncounter:\n  parameters: {max_items: 20}\n");
  Counter counter(options_for(42, good));
  EXPECT_EQ(counter.config().max_items, 20);
  EXPECT_DOUBLE_EQ(counter.config().gain, 2.0);

  const auto wrong_type = write_file("wrong_type.yaml", "counter:\n  parameters: {max_items: many}\n");
  try {
    Counter bad(options_for(42, wrong_type));
    FAIL() << "a wrong type was accepted";
  } catch (const stap::ConfigError& e) {
    EXPECT_EQ(e.key(), "max_items");
    EXPECT_NE(std::string(e.what()).find("wrong_type.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected an integer"), std::string::npos) << e.what();
  }
  const auto unknown = write_file("unknown.yaml", "counter:\n  parameters: {max_itemz: 3}\n");
  try {
    Counter bad(options_for(42, unknown));
    FAIL() << "an unknown key was accepted";
  } catch (const stap::ConfigError& e) {
    EXPECT_EQ(e.key(), "max_itemz");
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
  }
}

TEST(Component, SetParametersValidatesLikeTheFile) {
  Counter counter(options_for(43));
  counter.bring_up();
  auto tool = make_participant(43, "tool");
  auto set = [&](const std::string& name, const std::string& value) {
    msg::SetParametersRequest request;
    msg::Parameter parameter;
    parameter.name(name);
    parameter.value_yaml(value);
    request.parameters().push_back(parameter);
    return call<msg::SetParametersRequestPubSubType, msg::SetParametersReplyPubSubType>(
        tool, "counter/set_parameters", request);
  };
  const auto wrong_type = set("max_items", "lots");
  EXPECT_EQ(wrong_type.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(wrong_type.status().message().find("'max_items'"), std::string::npos) << wrong_type.status().message();
  const auto unknown = set("speed", "3");
  EXPECT_EQ(unknown.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(unknown.status().message().find("'speed'"), std::string::npos);
  const auto out_of_range = set("max_items", "1000");
  EXPECT_EQ(out_of_range.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(out_of_range.status().message().find("[1, 100]"), std::string::npos);
  EXPECT_EQ(counter.config().max_items, 10) << "rejected calls leave the value alone";

  const auto ok = set("max_items", "60");
  EXPECT_EQ(ok.status().code(), msg::STATUS_OK) << ok.status().message();
  ASSERT_EQ(ok.parameters().size(), 1u);
  EXPECT_EQ(ok.parameters()[0].value_yaml(), "60");
  EXPECT_EQ(counter.config().max_items, 60);
  // Cross-field validation: slow mode with 60 items is refused as a whole.
  const auto invalid_combination = set("mode", "slow");
  EXPECT_EQ(invalid_combination.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(counter.config().mode, "fast");

  msg::GetParametersRequest get;
  const auto all = call<msg::GetParametersRequestPubSubType, msg::GetParametersReplyPubSubType>(
      tool, "counter/get_parameters", get);
  EXPECT_EQ(all.parameters().size(), 3u);
  get.names({"nope"});
  EXPECT_EQ((call<msg::GetParametersRequestPubSubType, msg::GetParametersReplyPubSubType>(
                 tool, "counter/get_parameters", get).status().code()),
            msg::STATUS_NOT_FOUND);
  counter.shut_down();
}

// launch_scripts/supervise.sh passes the restart count in STAP_RESTARTS; ComponentStatusV2 reports it.
TEST(Component, RestartCountComesFromTheSupervisor) {
  unsetenv("STAP_RESTARTS");
  EXPECT_EQ(restarts_from_environment(), 0u);
  setenv("STAP_RESTARTS", "3", 1);
  EXPECT_EQ(restarts_from_environment(), 3u);
  for (const char* bad : {"-1", "two", "3x", "99999999999"}) {
    setenv("STAP_RESTARTS", bad, 1);
    EXPECT_THROW(restarts_from_environment(), std::invalid_argument) << bad;
  }
  unsetenv("STAP_RESTARTS");
}

}  // namespace
}  // namespace stap::dds
