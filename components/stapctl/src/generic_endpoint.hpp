#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include "stap_dds/participant.hpp"
#include "stap_dds/qos.hpp"
#include "stap_interfaces/type_registry.hpp"

namespace stapctl {

/// A reader for a topic whose type is known only by name at run time (through the type registry).
class GenericReader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  GenericReader(std::shared_ptr<stap::dds::Participant> participant, const std::string& topic,
                const stap_interfaces::TypeEntry& type, stap::dds::QosPreset preset);
  ~GenericReader() override;

  /// The next sample as YAML, or an undefined node (false in a test) after `timeout`.
  YAML::Node next(std::chrono::milliseconds timeout);
  /// The next sample `accept` returns true for, as YAML.
  template <class Predicate>
  YAML::Node next_matching(std::chrono::milliseconds timeout, Predicate accept) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return YAML::Node(YAML::NodeType::Undefined);
      std::shared_ptr<void> sample = next_sample(left);
      if (sample && accept(sample.get())) return type_.to_yaml(sample.get());
    }
  }
  bool wait_for_writers(std::chrono::milliseconds timeout);

 private:
  std::shared_ptr<void> next_sample(std::chrono::milliseconds timeout);
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;

  std::shared_ptr<stap::dds::Participant> participant_;
  const stap_interfaces::TypeEntry& type_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::shared_ptr<void>> samples_;
  int writers_ = 0;
};

/// A writer for a topic whose type is known only by name at run time.
class GenericWriter {
 public:
  GenericWriter(std::shared_ptr<stap::dds::Participant> participant, const std::string& topic,
                const stap_interfaces::TypeEntry& type, stap::dds::QosPreset preset);
  ~GenericWriter();
  bool write(void* sample) { return writer_->write(sample); }
  bool wait_for_readers(std::chrono::milliseconds timeout);

 private:
  std::shared_ptr<stap::dds::Participant> participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace stapctl
