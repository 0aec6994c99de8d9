#include <gtest/gtest.h>

#include "stap_dds/names.hpp"
#include "stap_dds/publisher.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_interfaces/msg/WorldPubSubTypes.h"
#include "test_support.hpp"

namespace stap::dds {
namespace {

using namespace testing;
using WorldStatePubSub = stap::msg::WorldStatePubSubType;

stap::msg::WorldState make_state(uint64_t sequence) {
  stap::msg::WorldState state;
  state.sequence_number(sequence);
  stap::msg::ObjectState box;
  box.name("blue_box");
  box.kind("box");
  box.position().x(0.5);
  box.box_size().z(0.106);
  state.objects().push_back(box);
  return state;
}

TEST(PubSub, EventsArriveInOrderWithTheirContent) {
  auto sender = make_participant(10, "sender");
  auto receiver = make_participant(10, "receiver");
  Subscription<WorldStatePubSub> subscription(receiver, topic_name("world_state"), QosPreset::kEvents);
  Publisher<WorldStatePubSub> publisher(sender, topic_name("world_state"), QosPreset::kEvents);
  ASSERT_TRUE(publisher.wait_for_subscribers(1, 10s));
  for (uint64_t i = 1; i <= 5; ++i) ASSERT_TRUE(publisher.publish(make_state(i)));
  ASSERT_TRUE(subscription.wait_for_samples(5, 10s));
  const auto latest = subscription.latest();
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(latest->sequence_number(), 5u);
  ASSERT_EQ(latest->objects().size(), 1u);
  EXPECT_EQ(latest->objects()[0].name(), "blue_box");
  EXPECT_DOUBLE_EQ(latest->objects()[0].box_size().z(), 0.106);
}

TEST(PubSub, LatchedStateReachesALateJoiner) {
  auto sender = make_participant(11, "sender");
  Publisher<WorldStatePubSub> publisher(sender, topic_name("world_state"), QosPreset::kLatchedState);
  ASSERT_TRUE(publisher.publish(make_state(1)));
  ASSERT_TRUE(publisher.publish(make_state(2)));
  // The reader is created after both samples were written: it must still get the last one, and only it.
  auto receiver = make_participant(11, "late");
  Subscription<WorldStatePubSub> subscription(receiver, topic_name("world_state"), QosPreset::kLatchedState);
  ASSERT_TRUE(subscription.wait_for_samples(1, 10s));
  EXPECT_EQ(subscription.latest()->sequence_number(), 2u);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(subscription.received(), 1u);
}

TEST(PubSub, TopicWithAnotherTypeIsRefused) {
  auto participant = make_participant(12);
  Publisher<WorldStatePubSub> publisher(participant, topic_name("x"), QosPreset::kEvents);
  EXPECT_THROW((Publisher<stap::msg::SkillCallPubSubType>(participant, topic_name("x"), QosPreset::kEvents)),
               DdsError);
}

TEST(Participant, MissingProfileIsAnErrorNotAFallback) {
  ParticipantOptions options;
  options.domain_id = 13;
  options.profiles_file = "/nonexistent/profile.xml";
  EXPECT_THROW(Participant{options}, DdsError);
  options.profiles_file = "";
  options.profile = "no_such_profile";
  EXPECT_THROW(Participant{options}, DdsError);
}

TEST(Participant, DomainFromEnvironmentIsValidated) {
  setenv("STAP_DOMAIN_ID", "300", 1);
  EXPECT_THROW(domain_id_from_environment(), DdsError);
  setenv("STAP_DOMAIN_ID", "7", 1);
  EXPECT_EQ(domain_id_from_environment(), 7);
  unsetenv("STAP_DOMAIN_ID");
  EXPECT_EQ(domain_id_from_environment(), 0);
}

}  // namespace
}  // namespace stap::dds
