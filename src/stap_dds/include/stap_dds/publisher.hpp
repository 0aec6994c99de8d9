#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include "stap_dds/errors.hpp"
#include "stap_dds/participant.hpp"
#include "stap_dds/qos.hpp"

namespace stap::dds {

/// Counts the matched readers of a writer, knows which they are, and lets callers wait for them.
class MatchCounter : public eprosima::fastdds::dds::DataWriterListener {
 public:
  using Guid = eprosima::fastrtps::rtps::GUID_t;
  using GuidPrefix = eprosima::fastrtps::rtps::GuidPrefix_t;

  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = status.current_count;
    const Guid reader = eprosima::fastrtps::rtps::iHandle2GUID(status.last_subscription_handle);
    if (status.current_count_change > 0) readers_.insert(reader);
    if (status.current_count_change < 0) readers_.erase(reader);
    changed_.notify_all();
    if (status.current_count_change > 0 && on_reader_matched_) on_reader_matched_(reader);
    if (status.current_count_change < 0 && on_participant_left_ && !has_reader_in_locked(reader.guidPrefix)) {
      on_participant_left_(reader.guidPrefix);
    }
  }
  /// Called (on a DDS thread, with the counter locked: keep it short) for every newly matched reader.
  void on_reader_matched(std::function<void(const Guid&)> callback) {
    std::lock_guard<std::mutex> lock(mutex_);
    on_reader_matched_ = std::move(callback);
  }
  /// Called (on a DDS thread, with the counter locked: keep it short) when the last matched reader of a
  /// participant left: its application deleted it, or the participant's discovery lease ran out (a dead process).
  void on_participant_left(std::function<void(const GuidPrefix&)> callback) {
    std::lock_guard<std::mutex> lock(mutex_);
    on_participant_left_ = std::move(callback);
  }
  int matched() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }

  bool wait_for(int count, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return matched_ >= count; });
  }
  std::set<Guid> matched_readers() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return readers_;
  }
  /// Waits until a reader of participant `participant` is matched. @returns its GUID, or nothing on timeout.
  std::optional<Guid> wait_for_reader_in(const GuidPrefix& participant, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<Guid> found;
    changed_.wait_for(lock, timeout, [&] {
      for (const Guid& reader : readers_) {
        if (reader.guidPrefix == participant) {
          found = reader;
          return true;
        }
      }
      return false;
    });
    return found;
  }

 private:
  bool has_reader_in_locked(const GuidPrefix& participant) const {
    for (const Guid& reader : readers_) {
      if (reader.guidPrefix == participant) return true;
    }
    return false;
  }

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  int matched_ = 0;
  std::set<Guid> readers_;
  std::function<void(const Guid&)> on_reader_matched_;
  std::function<void(const GuidPrefix&)> on_participant_left_;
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
  MatchCounter& matches() { return matches_; }
  bool wait_for_subscribers(int count, std::chrono::milliseconds timeout) { return matches_.wait_for(count, timeout); }
  eprosima::fastdds::dds::DataWriter* writer() const { return writer_; }

 private:
  std::shared_ptr<Participant> participant_;
  MatchCounter matches_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace stap::dds
