#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastrtps/utils/IPLocator.h>

#include <set>
#include <vector>

#include "stap_dds/component.hpp"
#include "stap_dds/publisher.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_interfaces/msg/WorldPubSubTypes.h"
#include "test_support.hpp"

namespace stap::dds {
namespace {

using namespace testing;
using eprosima::fastrtps::rtps::Locator_t;

TEST(Discovery, TwelveParticipantsOnOneHostAllMatch) {
  constexpr int kParticipants = 12;
  std::vector<std::shared_ptr<Participant>> participants;
  std::vector<std::unique_ptr<Publisher<stap::msg::WorldStatePubSubType>>> writers;
  std::vector<std::unique_ptr<Subscription<stap::msg::WorldStatePubSubType>>> readers;
  for (int i = 0; i < kParticipants; ++i) {
    participants.push_back(make_participant(60, "p" + std::to_string(i)));
    writers.push_back(std::make_unique<Publisher<stap::msg::WorldStatePubSubType>>(
        participants.back(), topic_name("crowd"), QosPreset::kEvents));
    readers.push_back(std::make_unique<Subscription<stap::msg::WorldStatePubSubType>>(
        participants.back(), topic_name("crowd"), QosPreset::kEvents));
  }
  // Every reader matching every writer means every participant discovered every other one.
  for (int i = 0; i < kParticipants; ++i) {
    EXPECT_TRUE(readers[i]->wait_for_publishers(kParticipants, 30s))
        << "participant " << i << " matched only " << readers[i]->matched() << " writers";
  }
}

// Records every locator that remote participants announce.
class LocatorRecorder : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    names_.insert(info.info.m_participantName.to_string());
    auto add = [&](const auto& list, bool multicast) {
      for (const auto& locator : list) locators_.push_back({locator, multicast});
    };
    add(info.info.metatraffic_locators.unicast, false);
    add(info.info.metatraffic_locators.multicast, true);
    add(info.info.default_locators.unicast, false);
    add(info.info.default_locators.multicast, true);
    changed_.notify_all();
  }
  bool wait_for(const std::set<std::string>& names, std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] {
      for (const auto& n : names) {
        if (!names_.count(n)) return false;
      }
      return true;
    });
  }
  std::vector<std::pair<Locator_t, bool>> locators() {
    std::lock_guard<std::mutex> lock(mutex_);
    return locators_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::set<std::string> names_;
  std::vector<std::pair<Locator_t, bool>> locators_;
};

class Quiet : public Component {
 public:
  explicit Quiet(ComponentOptions options) : Component("test::Quiet", std::move(options)) {}
};

// Run by .ci/run in the host network namespace too, where real interfaces exist: a participant that
// announced one of them (or any multicast locator) would send traffic off the machine.
TEST(Discovery, RuntimeParticipantsAnnounceOnlySharedMemoryAndLoopback) {
  LocatorRecorder recorder;
  ParticipantOptions observer_options;
  observer_options.domain_id = 61;
  observer_options.name = "observer";
  observer_options.listener = &recorder;
  Participant observer(observer_options);

  auto plain = make_participant(61, "plain_participant");
  ComponentOptions component_options;
  component_options.name = "quiet_component";
  component_options.participant_options.domain_id = 61;
  Quiet component(component_options);

  ASSERT_TRUE(recorder.wait_for({"plain_participant", "quiet_component"}, 30s));
  const auto locators = recorder.locators();
  ASSERT_FALSE(locators.empty());
  int shared_memory = 0;
  int udp_loopback = 0;
  for (const auto& [locator, multicast] : locators) {
    EXPECT_FALSE(multicast) << "multicast locator announced: " << locator;
    if (locator.kind == LOCATOR_KIND_SHM) {
      ++shared_memory;
    } else {
      EXPECT_EQ(locator.kind, LOCATOR_KIND_UDPv4) << locator;
      EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(locator), "127.0.0.1") << locator;
      ++udp_loopback;
    }
  }
  EXPECT_GT(shared_memory, 0) << "user data should go through shared memory";
  EXPECT_GT(udp_loopback, 0) << "UDP on 127.0.0.1 must stay for clients of other DDS vendors";
}

}  // namespace
}  // namespace stap::dds
