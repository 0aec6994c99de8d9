#include "graph.hpp"

namespace stapctl {

Graph::Graph(int domain_id) {
  stap::dds::ParticipantOptions options;
  options.name = "stapctl";
  options.domain_id = domain_id;
  options.listener = this;
  participant_ = std::make_shared<stap::dds::Participant>(options);
}

void Graph::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
  std::lock_guard<std::mutex> lock(mutex_);
  TopicInfo& topic = topics_[info.info.topicName().to_string()];
  topic.type = info.info.typeName().to_string();
  if (info.status == Status::DISCOVERED_WRITER) {
    ++topic.writers;
    topic.transient_local_writer =
        topic.transient_local_writer ||
        info.info.m_qos.m_durability.kind != eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  } else if (info.status == Status::REMOVED_WRITER) {
    topic.writers = std::max(0, topic.writers - 1);
  }
  changed_.notify_all();
}

void Graph::on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                    eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
  std::lock_guard<std::mutex> lock(mutex_);
  TopicInfo& topic = topics_[info.info.topicName().to_string()];
  topic.type = info.info.typeName().to_string();
  if (info.status == Status::DISCOVERED_READER) {
    ++topic.readers;
  } else if (info.status == Status::REMOVED_READER) {
    topic.readers = std::max(0, topic.readers - 1);
  }
  changed_.notify_all();
}

bool Graph::wait_for_topic(const std::string& topic, std::chrono::milliseconds timeout, bool need_writer) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] {
    auto found = topics_.find(topic);
    if (found == topics_.end()) return false;
    return need_writer ? found->second.writers > 0 : found->second.readers > 0;
  });
}

std::map<std::string, TopicInfo> Graph::topics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return topics_;
}

}  // namespace stapctl
