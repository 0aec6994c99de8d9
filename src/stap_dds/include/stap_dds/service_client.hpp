#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "stap_dds/names.hpp"
#include "stap_dds/publisher.hpp"
#include "stap_dds/service_status.hpp"

namespace stap::dds {

struct CallOptions {
  /// The whole call, including waiting for the server to be discovered.
  std::chrono::milliseconds timeout{5000};
  /// Send the same request (same header) again after this long without a reply; zero: never. The server
  /// executes it once; resends cover a sample lost to a late match.
  std::chrono::milliseconds resend_period{1000};
};

std::string make_client_id(const Participant& participant);

/// Calls a ServiceServer. Thread-safe: several threads may call at once; each gets its own reply, and replies
/// meant for other clients of the same service are ignored.
template <class RequestPubSubType, class ReplyPubSubType>
class ServiceClient : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Request = typename RequestPubSubType::type;
  using Reply = typename ReplyPubSubType::type;

  /// @throws DdsError when the topics, reader or writer cannot be created.
  ServiceClient(std::shared_ptr<Participant> participant, const std::string& service)
      : participant_(participant),
        service_(service),
        client_id_(make_client_id(*participant)),
        requests_(participant, request_topic_name(service), QosPreset::kServices) {
    auto* topic = participant_->template topic<ReplyPubSubType>(reply_topic_name(service));
    reader_ = participant_->subscriber()->create_datareader(
        topic, reader_qos(QosPreset::kServices), this,
        eprosima::fastdds::dds::StatusMask::data_available() << eprosima::fastdds::dds::StatusMask::subscription_matched());
    if (reader_ == nullptr) throw DdsError("could not create the reply reader of service '" + service + "'");
  }
  ~ServiceClient() override {
    reader_->set_listener(nullptr);
    participant_->subscriber()->delete_datareader(reader_);
  }
  ServiceClient(const ServiceClient&) = delete;
  ServiceClient& operator=(const ServiceClient&) = delete;

  const std::string& client_id() const { return client_id_; }
  const std::string& service() const { return service_; }

  /// True once a server's request reader and reply writer are both matched.
  bool wait_for_server(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    if (!requests_.wait_for_subscribers(1, timeout)) return false;
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_until(lock, deadline, [&] { return reply_writers_ > 0; });
  }

  /// Sends `request` (its header is filled in here) and waits for the reply.
  /// @returns the server's reply, or a reply whose status is TIMEOUT when none came within `options.timeout`.
  Reply call(Request request, const CallOptions& options = {}) {
    const auto start = std::chrono::steady_clock::now();
    const auto deadline = start + options.timeout;
    const uint64_t sequence_number = ++next_sequence_number_;
    request.header().client_id(client_id_);
    request.header().sequence_number(sequence_number);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_.emplace(sequence_number, std::nullopt);
    }
    std::optional<Reply> reply;
    if (wait_for_server(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - start))) {
      requests_.publish(request);
      std::unique_lock<std::mutex> lock(mutex_);
      for (;;) {
        auto next_resend = options.resend_period.count() > 0 ? std::chrono::steady_clock::now() + options.resend_period
                                                              : deadline;
        if (next_resend > deadline) next_resend = deadline;
        changed_.wait_until(lock, next_resend, [&] { return pending_[sequence_number].has_value(); });
        if (pending_[sequence_number].has_value() || std::chrono::steady_clock::now() >= deadline) break;
        lock.unlock();
        requests_.publish(request);
        lock.lock();
      }
      reply = std::move(pending_[sequence_number]);
      pending_.erase(sequence_number);
      if (reply) return std::move(*reply);
      return timeout_reply(request, "no reply from '" + service_ + "' within " +
                                        std::to_string(options.timeout.count()) + " ms");
    }
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.erase(sequence_number);
    return timeout_reply(request, "no server for '" + service_ + "' matched within " +
                                      std::to_string(options.timeout.count()) + " ms");
  }

 private:
  static Reply timeout_reply(const Request& request, const std::string& message) {
    Reply reply;
    reply.header(request.header());
    reply.status(make_status(stap::msg::STATUS_TIMEOUT, message));
    return reply;
  }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Reply reply;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&reply, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || reply.header().client_id() != client_id_) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      auto waiting = pending_.find(reply.header().sequence_number());
      // A second copy of a reply (answer to a resend) finds the slot filled or gone; drop it.
      if (waiting == pending_.end() || waiting->second.has_value()) continue;
      waiting->second = std::move(reply);
      changed_.notify_all();
      reply = Reply();
    }
  }

  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    std::lock_guard<std::mutex> lock(mutex_);
    reply_writers_ = status.current_count;
    changed_.notify_all();
  }

  std::shared_ptr<Participant> participant_;
  std::string service_;
  std::string client_id_;
  Publisher<RequestPubSubType> requests_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<uint64_t> next_sequence_number_{0};
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<uint64_t, std::optional<Reply>> pending_;
  int reply_writers_ = 0;
};

}  // namespace stap::dds
