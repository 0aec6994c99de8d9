#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "stap_dds/errors.hpp"
#include "stap_dds/participant.hpp"
#include "stap_dds/qos.hpp"

namespace stap::dds {

/// A typed reader on one topic. Each sample goes to the callback (on a DDS thread; keep it short) and becomes
/// the latest value, which `latest()` and `wait_for_sample()` give.
template <class PubSubType>
class Subscription : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Message = typename PubSubType::type;
  using Callback = std::function<void(const Message&)>;

  /// @throws DdsError when the reader cannot be created.
  Subscription(std::shared_ptr<Participant> participant, const std::string& topic, QosPreset preset,
               Callback callback = {})
      : participant_(std::move(participant)), callback_(std::move(callback)) {
    auto* dds_topic = participant_->template topic<PubSubType>(topic);
    reader_ = participant_->subscriber()->create_datareader(dds_topic, reader_qos(preset), this,
                                                            eprosima::fastdds::dds::StatusMask::data_available() <<
                                                                eprosima::fastdds::dds::StatusMask::subscription_matched());
    if (reader_ == nullptr) throw DdsError("could not create a reader on '" + topic + "'");
  }
  ~Subscription() override {
    reader_->set_listener(nullptr);
    participant_->subscriber()->delete_datareader(reader_);
  }
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

  std::optional<Message> latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }
  std::size_t received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  /// Waits until at least `count` samples have arrived in total.
  bool wait_for_samples(std::size_t count, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return received_ >= count; });
  }
  int matched() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }
  bool wait_for_publishers(int count, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return matched_ >= count; });
  }
  eprosima::fastdds::dds::DataReader* reader() const { return reader_; }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Message message;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&message, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (callback_) callback_(message);
      std::lock_guard<std::mutex> lock(mutex_);
      latest_ = message;
      ++received_;
      changed_.notify_all();
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = status.current_count;
    changed_.notify_all();
  }

  std::shared_ptr<Participant> participant_;
  Callback callback_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Message> latest_;
  std::size_t received_ = 0;
  int matched_ = 0;
};

}  // namespace stap::dds
