#pragma once

// stapctl solve --resend-after-restart S: a solve whose executive died under it (UNAVAILABLE: the server left
// the graph; or no reply in time), or that reached a restarted executive still starting (UNAVAILABLE
// "component 'executive' is starting"), is sent again, with the same header, once an executive of that name is
// back and active. A restarted executive with a journal (journal_dir) answers it from the journal: aborted when
// the old one died while it ran, or the reply the old one had finished; one it never started runs now (a
// component's refusal while starting is not kept in the reply cache). The same header makes the resend safe
// wherever it lands: a server that has the request running ignores it, one that answered it answers again.
//
// ServiceClient numbers every call itself, so the resend goes through a writer and a reader of its own on the
// service's topics, in the participant of the first call (whose client id the header carries).

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "stap_dds/names.hpp"
#include "stap_dds/publisher.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/service_status.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_interfaces/msg/ComponentPubSubTypes.h"

namespace stapctl {

/// Polls `component`/get_state until it answers ACTIVE. @returns false when `deadline` passed first.
inline bool wait_until_active(const std::shared_ptr<stap::dds::Participant>& participant, const std::string& component,
                              std::chrono::steady_clock::time_point deadline) {
  using namespace std::chrono_literals;
  namespace msg = stap::msg;
  stap::dds::ServiceClient<msg::GetLifecycleStateRequestPubSubType, msg::GetLifecycleStateReplyPubSubType> state(
      participant, component + "/get_state");
  while (std::chrono::steady_clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    const auto reply = state.call(msg::GetLifecycleStateRequest(), stap::dds::CallOptions{std::min(left, 2000ms), 500ms});
    if (reply.status().code() == msg::STATUS_OK && reply.state() == msg::LIFECYCLE_ACTIVE) return true;
    std::this_thread::sleep_for(200ms);
  }
  return false;
}

/// Sends `request` (its header already set) on `service` and waits up to `timeout` for the reply with that
/// header, sending it again every second (the same header: the server runs it at most once).
/// @returns the reply, or nothing on timeout.
template <class RequestPubSub, class ReplyPubSub>
std::optional<typename ReplyPubSub::type> send_with_header(const std::shared_ptr<stap::dds::Participant>& participant,
                                                           const std::string& service,
                                                           const typename RequestPubSub::type& request,
                                                           std::chrono::milliseconds timeout) {
  using namespace std::chrono_literals;
  using Reply = typename ReplyPubSub::type;
  std::mutex mutex;
  std::condition_variable arrived;
  std::optional<Reply> answer;
  stap::dds::Subscription<ReplyPubSub> replies(
      participant, stap::dds::reply_topic_name(service), stap::dds::QosPreset::kServices, [&](const Reply& reply) {
        if (reply.header().client_id() != request.header().client_id() ||
            reply.header().sequence_number() != request.header().sequence_number()) {
          return;
        }
        std::lock_guard<std::mutex> lock(mutex);
        if (!answer) answer = reply;
        arrived.notify_all();
      });
  stap::dds::Publisher<RequestPubSub> requests(participant, stap::dds::request_topic_name(service),
                                               stap::dds::QosPreset::kServices);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  };
  if (!requests.wait_for_subscribers(1, left()) || !replies.wait_for_publishers(1, left())) return std::nullopt;
  std::unique_lock<std::mutex> lock(mutex);
  while (!answer && std::chrono::steady_clock::now() < deadline) {
    lock.unlock();
    requests.publish(request);
    lock.lock();
    arrived.wait_for(lock, std::min(left(), std::chrono::milliseconds(1000)), [&] { return answer.has_value(); });
  }
  return answer;
}

/// The first call; when it ends UNAVAILABLE or TIMEOUT and `resend_after` is positive, waits up to
/// `resend_after` for `component` to be active again and sends the request again with the first call's header.
template <class RequestPubSub, class ReplyPubSub>
typename ReplyPubSub::type call_with_resend(int domain_id, const std::string& component, const std::string& service,
                                            const typename RequestPubSub::type& request,
                                            std::chrono::milliseconds timeout, std::chrono::milliseconds resend_after) {
  namespace msg = stap::msg;
  stap::dds::ParticipantOptions participant_options;
  participant_options.name = "stapctl";
  participant_options.domain_id = domain_id;
  auto participant = std::make_shared<stap::dds::Participant>(participant_options);
  stap::dds::ServiceClient<RequestPubSub, ReplyPubSub> client(participant, service);
  typename ReplyPubSub::type reply = client.call(request, stap::dds::CallOptions{timeout, std::chrono::milliseconds(1000)});
  const auto code = reply.status().code();
  if (resend_after.count() <= 0 || (code != msg::STATUS_UNAVAILABLE && code != msg::STATUS_TIMEOUT)) return reply;
  typename RequestPubSub::type again = request;
  again.header(reply.header());  // the client id and sequence number the first call used
  std::cerr << "stapctl: " << stap::dds::to_string(code) << ": " << reply.status().message() << "\n"
            << "stapctl: resending request " << again.header().client_id() << " #" << again.header().sequence_number()
            << " to '" << service << "' once '" << component << "' is active (waiting up to "
            << resend_after.count() / 1000.0 << " s)\n";
  if (!wait_until_active(participant, component, std::chrono::steady_clock::now() + resend_after)) {
    reply.status(stap::dds::make_status(msg::STATUS_TIMEOUT, "'" + component + "' was not active again within " +
                                                                 std::to_string(resend_after.count()) +
                                                                 " ms; the request was not resent"));
    return reply;
  }
  if (auto answer = send_with_header<RequestPubSub, ReplyPubSub>(participant, service, again, timeout)) {
    std::cerr << "stapctl: the resend was answered\n";
    return *answer;
  }
  reply.status(stap::dds::make_status(msg::STATUS_TIMEOUT, "no reply to the resend from '" + service + "' within " +
                                                               std::to_string(timeout.count()) + " ms"));
  return reply;
}

}  // namespace stapctl
