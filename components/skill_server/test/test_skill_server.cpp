// The component over DDS: Rollout and PolicyAction round trips, bad input gets INVALID_ARGUMENT and the server
// keeps serving, the library info is latched, and configure fails with the reason for a mismatched library.
// Domains 110-119 belong to skill_server's tests.

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "library_fixture.hpp"
#include "skill_server/skill_server.hpp"
#include "stap_dds/names.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_dds/testing.hpp"

namespace skill_server {
namespace {

using namespace std::chrono_literals;
namespace msg = stap::msg;
using RolloutClient = stap::dds::ServiceClient<msg::RolloutRequestPubSubType, msg::RolloutReplyPubSubType>;
using ActionClient = stap::dds::ServiceClient<msg::PolicyActionRequestPubSubType, msg::PolicyActionReplyPubSubType>;

std::shared_ptr<stap::dds::Participant> participant(int domain) {
  return stap::dds::testing::client_participant(domain);
}

std::unique_ptr<SkillServer> server(int domain, const std::string& library) {
  auto s = stap::dds::testing::make_component<SkillServer>("skills", domain);
  s->set_parameters({{"library_directory", YAML::Load(library)}, {"max_batch", YAML::Load("2000")}});
  return s;
}

std::string library(const std::string& name, const stap::NormalizationTable& table = stap::NormalizationTable::head()) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(dir);
  test::write_library(dir, table);
  return dir;
}

TEST(SkillServer, ServesRolloutsAndPolicyActionsOverDds) {
  auto s = server(110, library("dds_lib"));
  s->bring_up();
  auto p = participant(110);
  stap::dds::Subscription<msg::SkillLibraryInfoPubSubType> info(p, stap::dds::topic_name("skills/info"),
                                                                stap::dds::QosPreset::kLatchedState);
  RolloutClient rollout(p, "skills/rollout");
  const auto reply = rollout.call(test::rollout_request(1000, 2), {30s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.log_success().size(), 1000u);
  EXPECT_EQ(reply.best_states().size(), 6u);
  ActionClient action(p, "skills/policy_action");
  msg::PolicyActionRequest pa;
  pa.state(test::scene());
  pa.call(test::call("pull", {"red_box", "hook"}));
  const auto a = action.call(pa, {30s, 1s});
  ASSERT_EQ(a.status().code(), msg::STATUS_OK) << a.status().message();
  EXPECT_LE(std::abs(a.action()[0]), 1.0);
  for (int i = 0; i < 100 && !info.latest(); ++i) std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(info.latest().has_value());
  EXPECT_EQ(info.latest()->skills().size(), 4u);
  EXPECT_EQ(info.latest()->max_batch(), 2000u);
}

TEST(SkillServer, AnswersBadInputWithAnErrorAndKeepsServing) {
  auto s = server(111, library("dds_lib_bad"));
  s->bring_up();
  RolloutClient rollout(participant(111), "skills/rollout");
  auto bad = test::rollout_request(10);
  bad.skeleton()[0].skill("teleport");
  auto reply = rollout.call(bad, {30s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("teleport"), std::string::npos) << reply.status().message();
  bad = test::rollout_request(10);
  bad.batch(3000);
  reply = rollout.call(bad, {30s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT) << reply.status().message();
  bad = test::rollout_request(10);
  bad.initial_state().end_effector().position().z(std::nan(""));
  reply = rollout.call(bad, {30s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT) << reply.status().message();
  reply = rollout.call(test::rollout_request(10), {30s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
}

TEST(SkillServer, CarriesAPlannerSizedBatchInOneCall) {
  auto s = server(113, library("dds_lib_large"));
  s->set_parameters({{"max_batch", YAML::Load("10000")}});
  s->bring_up();
  RolloutClient rollout(participant(113), "skills/rollout");
  const auto start = std::chrono::steady_clock::now();
  const auto reply = rollout.call(test::rollout_request(10000, 10), {60s, 5s});  // 320 kB of actions
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.log_success().size(), 10000u);
  EXPECT_EQ(reply.q_mean().size(), 20000u);
  RecordProperty("round_trip_s", std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
  RecordProperty("compute_s", std::to_string(reply.compute_time_s()));
}

TEST(SkillServer, ConfigureFailsWithTheReasonForAMismatchedLibrary) {
  auto s = server(112, library("dds_lib_mismatch", stap::NormalizationTable::paper_era()));
  const auto result = s->change_state(msg::TRANSITION_CONFIGURE);
  EXPECT_FALSE(result.success);
  EXPECT_NE(result.message.find("normali"), std::string::npos) << result.message;
}

}  // namespace
}  // namespace skill_server
