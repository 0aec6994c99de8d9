#pragma once

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "stap_dds/participant.hpp"

namespace stapctl {

/// What discovery tells about one topic: its type and whether its writers are latched (transient local).
struct TopicInfo {
  std::string type;
  int writers = 0;
  int readers = 0;
  bool transient_local_writer = false;
};

/// A participant that watches discovery and records every topic of the graph.
class Graph : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit Graph(int domain_id);

  /// Waits up to `timeout` for the named topic to appear (returns early once it has a writer or reader).
  bool wait_for_topic(const std::string& topic, std::chrono::milliseconds timeout, bool need_writer);
  std::map<std::string, TopicInfo> topics() const;
  std::shared_ptr<stap::dds::Participant> participant() const { return participant_; }

  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, TopicInfo> topics_;
  std::shared_ptr<stap::dds::Participant> participant_;
};

}  // namespace stapctl
