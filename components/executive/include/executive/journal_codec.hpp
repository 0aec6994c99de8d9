#pragma once

// Message level of the executive's journal (journal.hpp): requests and replies as their CDR bytes (what DDS
// carried, decoded again through the same checked type support), the validator of recovered entries, and a
// journalled service call in two halves: at intake, answer from the journal when the request is known (aborted or
// done), else record it; at its turn, run it and record its reply.

#include <cstring>
#include <memory>
#include <optional>
#include <string>

#include "executive/journal.hpp"
#include "stap_dds/checked_type_support.hpp"
#include "stap_dds/service_status.hpp"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_interfaces/msg/SolveV2PubSubTypes.h"

namespace executive {

template <class PubSub>
std::string to_cdr(const typename PubSub::type& message) {
  PubSub type;
  auto* data = const_cast<typename PubSub::type*>(&message);  // the generated API takes void*; it only reads
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error("could not serialize a " + std::string(type.getName()));
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

/// @returns false when `bytes` are not a valid CDR sample of the type.
template <class PubSub>
bool from_cdr(const std::string& bytes, typename PubSub::type& message) {
  stap::dds::CheckedTopicDataType type(std::make_shared<PubSub>());
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  return type.deserialize(&payload, &message);
}

/// The answer to a resend of a request the executive was running when it stopped: status UNAVAILABLE (nothing
/// was delivered; sending it again as a new request is safe), message starting "aborted:", and for solve_v2
/// solve_status SOLVE_STATUS_ABORTED. The old Solve reply has no solve_status: UNAVAILABLE is its closest word.
stap::msg::SolveReply aborted_reply(const stap::msg::SolveRequest& request);
stap::msg::SolveReplyV2 aborted_reply(const stap::msg::SolveRequestV2& request);

/// Accepts entries of "solve" and "solve_v2" whose bytes decode and whose request header is the key.
std::string validate_solve_entry(const JournalEntry& entry);

/// The intake half of a journalled call (the service server runs it as the request arrives, before it is
/// queued): a request the journal already has is answered from it (its reply, or aborted_reply); any other is
/// recorded as accepted and nothing is returned, so it goes to the queue. A journal that cannot be written refuses
/// the request (UNAVAILABLE): accepting it unrecorded would break the promise that it is never silently lost.
/// Without a journal (null) every request goes to the queue.
template <class RequestPubSub, class ReplyPubSub>
std::optional<typename ReplyPubSub::type> journal_intake(Journal* journal, const std::string& service,
                                                         const typename RequestPubSub::type& request) {
  using Reply = typename ReplyPubSub::type;
  if (journal == nullptr) return std::nullopt;
  const JournalKey key{service, request.header().client_id(), request.header().sequence_number()};
  if (const auto known = journal->find(key)) {
    Reply reply;
    if (known->state == JournalState::kDone && from_cdr<ReplyPubSub>(known->reply, reply)) return reply;
    // Aborted, or accepted by this run and not finished (a refusal of the component's moment, which is not
    // journalled): nothing was delivered.
    return aborted_reply(request);
  }
  try {
    journal->accept(key, to_cdr<RequestPubSub>(request));
  } catch (const std::exception& e) {
    Reply refused;
    refused.status(stap::dds::make_status(stap::msg::STATUS_UNAVAILABLE,
                                          std::string("the executive cannot write its journal: ") + e.what()));
    return refused;
  }
  return std::nullopt;
}

/// The execution half: runs `handler` for a request journal_intake accepted and records its reply. A handler's
/// exception becomes the reply's status (as the service server would map it) so that the journal holds the very
/// answer sent. Without a journal it just runs the handler.
template <class RequestPubSub, class ReplyPubSub, class Handler>
typename ReplyPubSub::type journal_run(Journal* journal, const std::string& service,
                                       const typename RequestPubSub::type& request, Handler&& handler) {
  using Reply = typename ReplyPubSub::type;
  if (journal == nullptr) return handler(request);
  Reply reply;
  try {
    reply = handler(request);
  } catch (...) {
    reply = Reply();
    reply.status(stap::dds::status_from_current_exception());
  }
  reply.header(request.header());
  try {
    journal->finish({service, request.header().client_id(), request.header().sequence_number()},
                    to_cdr<ReplyPubSub>(reply));
  } catch (const std::exception&) {
    // The reply still goes out; after a restart a resend would be answered aborted (its entry says accepted).
  }
  return reply;
}

/// Both halves in one call (intake, then the run when the intake did not answer): a journalled call outside a
/// service server.
template <class RequestPubSub, class ReplyPubSub, class Handler>
typename ReplyPubSub::type journalled(Journal* journal, const std::string& service,
                                      const typename RequestPubSub::type& request, Handler&& handler) {
  if (auto answer = journal_intake<RequestPubSub, ReplyPubSub>(journal, service, request)) {
    answer->header(request.header());
    return *answer;
  }
  return journal_run<RequestPubSub, ReplyPubSub>(journal, service, request, std::forward<Handler>(handler));
}

}  // namespace executive
