#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>

#include "stap_dds/names.hpp"
#include "stap_dds/publisher.hpp"
#include "stap_dds/reply_gate.hpp"
#include "stap_dds/service_status.hpp"

namespace stap::dds {

/// How a server treats requests that arrive while it is executing one.
struct ServiceOptions {
  /// Requests that may wait for the one executing; more are answered UNAVAILABLE (not cached: a resend once
  /// the queue has room is queued).
  std::size_t queue_capacity = 16;
  /// Answer FAILED_PRECONDITION ("busy") instead of queueing (e.g. a simulator that runs one primitive at a
  /// time); not cached either.
  bool reject_while_busy = false;
  /// Answered requests whose replies are kept, so that a resend is answered again instead of executed twice.
  std::size_t cached_replies = 32;
  /// How long a reply may wait for the requester's reply reader (see ReplyGate).
  ReplyGateOptions gate;
};

/// A DDS service: requests on rq/stap/<name>Request, replies on rr/stap/<name>Reply, correlated by the
/// request's header {client_id, sequence_number}, which the reply echoes.
///
/// Requests execute one at a time on the server's own thread, in arrival order. The handler's reply gets
/// the status it set (default OK); an exception becomes the status `status_from_current_exception` gives, and
/// the server keeps serving. A resend of a request that is in flight is ignored (its reply will come); a resend
/// of one already answered gets the cached reply, unless the handler threw a ServiceError with
/// ReplyCaching::kNotCached (Component's refusal while not active): then the resend is executed. Refusals of
/// the server's moment (busy, queue full) are not cached either. An optional intake sees every new request
/// before it is queued (the executive journals it there, so a queued request survives a crash) and may answer
/// it at once instead. When the requester of the executing request leaves the graph (its process died, or it
/// deleted its reply reader), the callback given to on_requester_left runs, so that a long handler can stop
/// working for nobody (planner_server cancels its plan). Replies leave
/// through a ReplyGate on a sender thread of their own: a reply waits until the requester's reply reader can
/// receive it, so a client sends each request once, whatever its DDS vendor.
template <class RequestPubSubType, class ReplyPubSubType>
class ServiceServer : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Request = typename RequestPubSubType::type;
  using Reply = typename ReplyPubSubType::type;
  using Handler = std::function<Reply(const Request&)>;
  /// Called on the reader's thread for each request that is neither a resend nor refused, before it is queued.
  /// A reply it returns is sent at once (with the request's header, not cached) and the request is not queued;
  /// an exception becomes that reply's status.
  using Intake = std::function<std::optional<Reply>(const Request&)>;

  /// @throws DdsError when the topics, reader or writer cannot be created.
  ServiceServer(std::shared_ptr<Participant> participant, const std::string& service, Handler handler,
                ServiceOptions options = {}, Intake intake = {})
      : participant_(participant),
        service_(service),
        handler_(std::move(handler)),
        intake_(std::move(intake)),
        options_(options),
        replies_(participant, reply_topic_name(service), QosPreset::kServices),
        gate_(replies_.matches(), replies_.writer(), [this] { return replies_.publish(Reply()); }, options.gate) {
    auto* topic = participant_->template topic<RequestPubSubType>(request_topic_name(service));
    replies_.matches().on_participant_left([this](const GuidPrefix& participant) { requester_left(participant); });
    worker_ = std::thread([this] { serve(); });
    sender_ = std::thread([this] { send_replies(); });
    reader_ = participant_->subscriber()->create_datareader(topic, reader_qos(QosPreset::kServices), this,
                                                            eprosima::fastdds::dds::StatusMask::data_available());
    if (reader_ == nullptr) {
      replies_.matches().on_participant_left({});
      stop_worker();
      throw DdsError("could not create the request reader of service '" + service + "'");
    }
  }

  ~ServiceServer() override {
    // Stop intake first so no listener call races the shutdown of the worker.
    reader_->set_listener(nullptr);
    participant_->subscriber()->delete_datareader(reader_);
    replies_.matches().on_participant_left({});
    stop_worker();
  }
  ServiceServer(const ServiceServer&) = delete;
  ServiceServer& operator=(const ServiceServer&) = delete;

  const std::string& name() const { return service_; }
  /// Requests executed so far (resends answered from the cache do not count).
  uint64_t executed() const { return executed_.load(); }
  bool busy() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return executing_ || !queue_.empty();
  }
  const ReplyGate& gate() const { return gate_; }

  /// `callback` runs (with locks held: keep it short, e.g. set a cancel flag) once per executed request whose
  /// requester leaves the graph (the last reply reader of its participant unmatched): on a DDS thread when it
  /// leaves during the execution; on the server's thread just before the handler is called when it left while
  /// the request was queued. Such queued requests are still executed (a restarted requester's resend of the
  /// same request waits for that reply).
  void on_requester_left(std::function<void()> callback) {
    std::lock_guard<std::mutex> lock(mutex_);
    requester_left_ = std::move(callback);
  }
  /// Whether the requester of the request being executed has left the graph. A handler that resets its own
  /// cancel state on entry checks this after the reset: the callback may have run just before the handler.
  bool executing_requester_left() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return executing_ && executing_requester_left_;
  }

 private:
  using Key = std::pair<std::string, uint64_t>;
  using GuidPrefix = ReplyGate::GuidPrefix;
  struct Pending {
    std::unique_ptr<Request> request;
    GuidPrefix requester;  // participant of the request's writer: where the reply reader is expected
    bool requester_left = false;  // its requester left the graph while the request waited in the queue
  };

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    auto request = std::make_unique<Request>();
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(request.get(), &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      admit(std::move(request), eprosima::fastrtps::rtps::iHandle2GUID(info.publication_handle).guidPrefix);
      request = std::make_unique<Request>();
    }
  }

  void admit(std::unique_ptr<Request> request, const GuidPrefix& requester) {
    const Key key{request->header().client_id(), request->header().sequence_number()};
    std::unique_lock<std::mutex> lock(mutex_);
    if (auto cached = answered_.find(key); cached != answered_.end()) {
      Reply reply = cached->second;
      lock.unlock();
      send(requester, std::move(reply));
      return;
    }
    if (in_flight_.count(key)) return;
    if (options_.reject_while_busy && (executing_ || !queue_.empty())) {
      // Not cached (nor below): they describe this moment, and a resend later must be served.
      answer_now(key, requester, lock, make_status(stap::msg::STATUS_FAILED_PRECONDITION,
                                        "'" + service_ + "' is busy executing another request; retry when it is done"));
      return;
    }
    if (queue_.size() >= options_.queue_capacity) {
      answer_now(key, requester, lock, make_status(stap::msg::STATUS_UNAVAILABLE,
                                        "'" + service_ + "' has " + std::to_string(queue_.size()) +
                                            " requests waiting; retry later"));
      return;
    }
    in_flight_.insert(key);  // a resend that arrives while the intake runs is ignored
    if (intake_) {
      lock.unlock();
      std::optional<Reply> answer;
      try {
        answer = intake_(*request);
      } catch (...) {
        answer = Reply();
        answer->status(status_from_current_exception());
      }
      lock.lock();
      if (answer) {
        in_flight_.erase(key);
        lock.unlock();
        answer->header(request->header());
        send(requester, std::move(*answer));
        return;
      }
    }
    queue_.push_back(Pending{std::move(request), requester});
    wake_.notify_one();
  }

  // Answers without executing (busy, queue full), not cached.
  void answer_now(const Key& key, const GuidPrefix& requester, std::unique_lock<std::mutex>& lock,
                  const stap::msg::ReplyStatus& status) {
    Reply reply;
    reply.header().client_id(key.first);
    reply.header().sequence_number(key.second);
    reply.status(status);
    lock.unlock();
    send(requester, std::move(reply));
  }

  void requester_left(const GuidPrefix& participant) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (Pending& pending : queue_) {
      if (pending.requester == participant) pending.requester_left = true;
    }
    if (executing_ && executing_requester_ == participant && !executing_requester_left_) {
      executing_requester_left_ = true;
      if (requester_left_) requester_left_();
    }
  }

  void remember(const Key& key, const Reply& reply) {
    answered_.emplace(key, reply);
    answer_order_.push_back(key);
    while (answer_order_.size() > options_.cached_replies) {
      answered_.erase(answer_order_.front());
      answer_order_.pop_front();
    }
  }

  void serve() {
    for (;;) {
      Pending pending;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        if (stopping_) return;
        pending = std::move(queue_.front());
        queue_.pop_front();
        executing_ = true;
        executing_requester_ = pending.requester;
        executing_requester_left_ = pending.requester_left;
        if (executing_requester_left_ && requester_left_) requester_left_();
      }
      const Request* request = pending.request.get();
      Reply reply;
      bool cache = true;
      try {
        reply = handler_(*request);
      } catch (const ServiceError& e) {
        reply = Reply();
        reply.status(make_status(e.code(), e.what()));
        cache = e.caching() == ReplyCaching::kCached;
      } catch (...) {
        reply = Reply();
        reply.status(status_from_current_exception());
      }
      reply.header(request->header());
      ++executed_;
      const Key key{request->header().client_id(), request->header().sequence_number()};
      {
        std::lock_guard<std::mutex> lock(mutex_);
        in_flight_.erase(key);
        if (cache) remember(key, reply);
        executing_ = false;
      }
      send(pending.requester, std::move(reply));
    }
  }

  void send(const GuidPrefix& requester, Reply reply) {
    std::lock_guard<std::mutex> lock(outgoing_mutex_);
    outgoing_.emplace_back(requester, std::move(reply));
    outgoing_wake_.notify_one();
  }

  // Replies leave in order; a reply to a requester the gate does not know yet waits for it (bounded).
  void send_replies() {
    for (;;) {
      std::pair<GuidPrefix, Reply> next;
      {
        std::unique_lock<std::mutex> lock(outgoing_mutex_);
        outgoing_wake_.wait(lock, [&] { return sending_stopped_ || !outgoing_.empty(); });
        if (sending_stopped_) return;
        next = std::move(outgoing_.front());
        outgoing_.pop_front();
      }
      gate_.open_for(next.first);
      replies_.publish(next.second);
    }
  }

  void stop_worker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (worker_.joinable()) worker_.join();
    gate_.stop();
    {
      std::lock_guard<std::mutex> lock(outgoing_mutex_);
      sending_stopped_ = true;
    }
    outgoing_wake_.notify_all();
    if (sender_.joinable()) sender_.join();
  }

  std::shared_ptr<Participant> participant_;
  std::string service_;
  Handler handler_;
  Intake intake_;
  ServiceOptions options_;
  Publisher<ReplyPubSubType> replies_;
  ReplyGate gate_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Pending> queue_;
  std::set<Key> in_flight_;
  std::map<Key, Reply> answered_;
  std::deque<Key> answer_order_;
  bool executing_ = false;
  GuidPrefix executing_requester_;
  bool executing_requester_left_ = false;
  std::function<void()> requester_left_;
  bool stopping_ = false;
  std::atomic<uint64_t> executed_{0};
  std::thread worker_;
  std::mutex outgoing_mutex_;
  std::condition_variable outgoing_wake_;
  std::deque<std::pair<GuidPrefix, Reply>> outgoing_;
  bool sending_stopped_ = false;
  std::thread sender_;
};

}  // namespace stap::dds
