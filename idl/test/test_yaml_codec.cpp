#include <gtest/gtest.h>

#include <cmath>

#include "stap_interfaces/type_registry.hpp"
#include "stap_interfaces/yaml_codec.hpp"
#include "stap_interfaces/yaml_codec_error.hpp"
#include "stap_interfaces/msg/SimulatorPubSubTypes.h"

namespace {

using stap_interfaces::from_yaml;
using stap_interfaces::to_yaml;

TEST(YamlCodec, SkillCallRoundTrip) {
  stap::msg::ExecutePrimitiveRequest request;
  from_yaml(YAML::Load("{header: {client_id: a, sequence_number: 7}, "
                       "call: {skill: pick, arguments: [hook, table], action: [0.1, -0.2, 0.3, 1]}}"),
            request);
  EXPECT_EQ(request.header().sequence_number(), 7u);
  EXPECT_EQ(request.call().arguments().at(1), "table");
  EXPECT_DOUBLE_EQ(request.call().action()[3], 1.0);

  stap::msg::ExecutePrimitiveRequest copy;
  from_yaml(to_yaml(request), copy);
  EXPECT_EQ(copy, request);
}

TEST(YamlCodec, ErrorsNameTheField) {
  stap::msg::ExecutePrimitiveRequest request;
  try {
    from_yaml(YAML::Load("{call: {skil: pick}}"), request);
    FAIL() << "accepted an unknown field";
  } catch (const stap_interfaces::YamlCodecError& e) {
    EXPECT_EQ(e.path(), "call.skil");
  }
  try {
    from_yaml(YAML::Load("{call: {action: [1, 2, 3]}}"), request);
    FAIL() << "accepted a short array";
  } catch (const stap_interfaces::YamlCodecError& e) {
    EXPECT_EQ(e.path(), "call.action");
  }
  try {
    from_yaml(YAML::Load("{header: {sequence_number: -1}}"), request);
    FAIL() << "accepted a negative unsigned";
  } catch (const stap_interfaces::YamlCodecError& e) {
    EXPECT_EQ(e.path(), "header.sequence_number");
  }
}

TEST(YamlCodec, EnumsAreWrittenByName) {
  stap::msg::ExecutePrimitiveReply reply;
  reply.status().code(stap::msg::STATUS_NOT_FOUND);
  EXPECT_EQ(to_yaml(reply)["status"]["code"].as<std::string>(), "STATUS_NOT_FOUND");
  stap::msg::ExecutePrimitiveReply copy;
  EXPECT_THROW(from_yaml(YAML::Load("{status: {code: STATUS_MAYBE}}"), copy), stap_interfaces::YamlCodecError);
}

TEST(YamlCodec, NonFiniteNumbersPassThroughForServersToReject) {
  stap::msg::SkillCall call;
  from_yaml(YAML::Load("{action: [.nan, 0, 0, 0]}"), call);
  EXPECT_TRUE(std::isnan(call.action()[0]));
}

TEST(TypeRegistry, KnowsEveryServiceType) {
  const auto* request = stap_interfaces::find_type("stap::msg::ResetRequest");
  ASSERT_NE(request, nullptr);
  EXPECT_TRUE(request->is_request);
  const auto* reply = stap_interfaces::find_type("stap::msg::ResetReply");
  ASSERT_NE(reply, nullptr);
  EXPECT_TRUE(reply->is_reply);
  EXPECT_EQ(stap_interfaces::find_type("stap::msg::NoSuchType"), nullptr);

  auto sample = request->make_sample();
  request->from_yaml(YAML::Load("{task: hook_reach_1, seed: 3}"), sample.get());
  request->set_header(sample.get(), "client", 12);
  EXPECT_EQ(request->get_header(sample.get()).second, 12u);
  EXPECT_EQ(request->to_yaml(sample.get())["task"].as<std::string>(), "hook_reach_1");
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> support(request->make_type_support());
  EXPECT_STREQ(support->getName(), "stap::msg::ResetRequest");
}

}  // namespace
