#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>

#include "stap_dds/errors.hpp"
#include "stap_dds/participant.hpp"
#include "stap_dds/qos.hpp"

namespace stap::dds {

/// Counts matched readers of a writer and lets callers wait for them.
class MatchCounter : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = status.current_count;
    changed_.notify_all();
  }
  int matched() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }
  bool wait_for(int count, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return matched_ >= count; });
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  int matched_ = 0;
};

/// A typed writer on one topic. `PubSubType` is a fastddsgen TopicDataType (its `type` is the message).
template <class PubSubType>
class Publisher {
 public:
  using Message = typename PubSubType::type;

  /// @param topic the full DDS topic name (see names.hpp).
  /// @throws DdsError when the writer cannot be created.
  Publisher(std::shared_ptr<Participant> participant, const std::string& topic, QosPreset preset)
      : participant_(std::move(participant)) {
    auto* dds_topic = participant_->template topic<PubSubType>(topic);
    writer_ = participant_->publisher()->create_datawriter(dds_topic, writer_qos(preset), &matches_,
                                                           eprosima::fastdds::dds::StatusMask::publication_matched());
    if (writer_ == nullptr) throw DdsError("could not create a writer on '" + topic + "'");
  }
  ~Publisher() {
    writer_->set_listener(nullptr);
    participant_->publisher()->delete_datawriter(writer_);
  }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// @returns false when DDS refused the sample (e.g. out of resources).
  bool publish(const Message& message) { return writer_->write(const_cast<Message*>(&message)); }

  int matched() const { return matches_.matched(); }
  bool wait_for_subscribers(int count, std::chrono::milliseconds timeout) { return matches_.wait_for(count, timeout); }
  eprosima::fastdds::dds::DataWriter* writer() const { return writer_; }

 private:
  std::shared_ptr<Participant> participant_;
  MatchCounter matches_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace stap::dds
