#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>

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
#include "stap_dds/server_watch.hpp"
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
        requests_(participant, request_topic_name(service), QosPreset::kServices),
        servers_(participant->lost_servers(), service) {
    namespace fdds = eprosima::fastdds::dds;
    auto* topic = participant_->template topic<ReplyPubSubType>(reply_topic_name(service));
    reader_ = participant_->subscriber()->create_datareader(
        topic, reader_qos(QosPreset::kServices), this,
        fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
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

  /// Whether the server(s) this client knew all died and no live one has come back (see ServerWatch).
  bool server_lost() {
    std::lock_guard<std::mutex> lock(mutex_);
    return servers_.server_lost();
  }

  /// Reply writers matched so far; a change means another server (e.g. a restarted one) appeared.
  uint64_t servers_matched() {
    std::lock_guard<std::mutex> lock(mutex_);
    return servers_.matches();
  }

  /// True once a server's request reader and reply writer are both matched.
  bool wait_for_server(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    if (!requests_.wait_for_subscribers(1, timeout)) return false;
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_until(lock, deadline, [&] { return servers_.ready(); });
  }

  /// Sends `request` (its header is filled in here) and waits for the reply.
  /// @returns the server's reply; or a reply whose status is UNAVAILABLE when the server died while the call
  ///          waited (it left the graph: the request is lost with it; a dead process leaves when its
  ///          participant's discovery lease ends), or when it had died before and no server came back within a
  ///          short rediscovery wait; or TIMEOUT when no reply came within `options.timeout`.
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
    // A server known dead is given a short time to come back, not the whole timeout.
    auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - start);
    if (participant_->lost_servers().lost_since(service_)) wait = std::min(wait, kRediscoveryWait);
    if (wait_for_server(wait)) {
      std::unique_lock<std::mutex> lock(mutex_);
      servers_.watch(sequence_number);
      lock.unlock();
      requests_.publish(request);
      lock.lock();
      auto settled = [&] { return pending_[sequence_number].has_value() || !servers_.lost(sequence_number).empty(); };
      for (;;) {
        auto next_resend = options.resend_period.count() > 0 ? std::chrono::steady_clock::now() + options.resend_period
                                                              : deadline;
        if (next_resend > deadline) next_resend = deadline;
        changed_.wait_until(lock, next_resend, settled);
        if (settled() || std::chrono::steady_clock::now() >= deadline) break;
        // A resend covers a sample lost to a late match; a server that matched since is another one, which
        // does not know the request (and must not execute it on a world it never had).
        if (servers_.new_server_since(sequence_number)) continue;
        lock.unlock();
        requests_.publish(request);
        lock.lock();
      }
      std::optional<Reply> reply = std::move(pending_[sequence_number]);
      const std::string lost = servers_.lost(sequence_number);
      pending_.erase(sequence_number);
      servers_.forget(sequence_number);
      if (reply) return std::move(*reply);
      if (!lost.empty()) return failed_reply(request, stap::msg::STATUS_UNAVAILABLE, lost + "; no reply will come");
      return failed_reply(request, stap::msg::STATUS_TIMEOUT,
                          "no reply from '" + service_ + "' within " + std::to_string(options.timeout.count()) + " ms");
    }
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.erase(sequence_number);
    if (const auto since = participant_->lost_servers().lost_since(service_)) {
      const auto ago = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - *since);
      return failed_reply(request, stap::msg::STATUS_UNAVAILABLE,
                          "the server of '" + service_ + "' died " + std::to_string(ago.count()) +
                              " ms ago and no live server has come back");
    }
    return failed_reply(request, stap::msg::STATUS_TIMEOUT,
                        "no server for '" + service_ + "' matched within " + std::to_string(options.timeout.count()) +
                            " ms");
  }

 private:
  /// How long a call waits for a server of a service whose server died (a restarted one is discovered and
  /// matched within about a second on loopback).
  static constexpr std::chrono::milliseconds kRediscoveryWait{2500};

  static Reply failed_reply(const Request& request, stap::msg::StatusCode code, const std::string& message) {
    Reply reply;
    reply.header(request.header());
    reply.status(make_status(code, message));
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
    const auto writer = eprosima::fastrtps::rtps::iHandle2GUID(status.last_publication_handle);
    std::lock_guard<std::mutex> lock(mutex_);
    if (status.current_count_change > 0) servers_.matched(writer);
    if (status.current_count_change < 0) servers_.unmatched(writer);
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
  ServerWatch servers_;
};

}  // namespace stap::dds
