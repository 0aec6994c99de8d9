#include "executive/journal_codec.hpp"

namespace executive {

namespace msg = stap::msg;

namespace {

const char* kAborted =
    "aborted: the executive stopped while it ran this request (journal entry of an earlier run); it did not "
    "finish and nothing more of it will run; send it again as a new request";

// The entry's bytes decode as the message its state keeps (a done entry's reply, else the request), and that
// message's header is the entry's key.
template <class PubSub>
std::string check_message(const JournalEntry& entry, const std::string& bytes, const char* what) {
  typename PubSub::type message;
  if (!from_cdr<PubSub>(bytes, message)) return std::string("its ") + what + " bytes are not a " + entry.key.service + " " + what;
  if (message.header().client_id() != entry.key.client_id ||
      message.header().sequence_number() != entry.key.sequence_number) {
    return std::string("its ") + what + "'s header is not its key";
  }
  return "";
}

template <class RequestPubSub, class ReplyPubSub>
std::string check(const JournalEntry& entry) {
  return entry.state == JournalState::kDone ? check_message<ReplyPubSub>(entry, entry.reply, "reply")
                                            : check_message<RequestPubSub>(entry, entry.request, "request");
}

}  // namespace

msg::SolveReply aborted_reply(const msg::SolveRequest& request) {
  msg::SolveReply reply;
  reply.header(request.header());
  reply.status(stap::dds::make_status(msg::STATUS_UNAVAILABLE, kAborted));
  reply.task(request.task());
  reply.seed(request.seed());
  reply.method(request.method());
  reply.preset(request.preset());
  return reply;
}

msg::SolveReplyV2 aborted_reply(const msg::SolveRequestV2& request) {
  msg::SolveReplyV2 reply;
  reply.header(request.header());
  reply.status(stap::dds::make_status(msg::STATUS_UNAVAILABLE, kAborted));
  reply.solve_status(msg::SOLVE_STATUS_ABORTED);
  reply.task(request.task());
  reply.problem(request.problem());
  reply.goal(request.goal());
  reply.seed(request.seed());
  reply.method(request.method());
  reply.preset(request.preset());
  reply.chosen(-1);
  return reply;
}

std::string validate_solve_entry(const JournalEntry& entry) {
  if (entry.key.service == "solve") return check<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(entry);
  if (entry.key.service == "solve_v2") return check<msg::SolveRequestV2PubSubType, msg::SolveReplyV2PubSubType>(entry);
  return "service '" + entry.key.service + "' is not one of the executive's journalled services (solve, solve_v2)";
}

}  // namespace executive
