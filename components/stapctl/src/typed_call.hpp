#pragma once

// One typed service call from a participant of stapctl's own (every command is one short-lived client).

#include <chrono>
#include <memory>
#include <string>

#include "stap_dds/participant.hpp"
#include "stap_dds/service_client.hpp"

namespace stapctl {

template <class RequestPubSub, class ReplyPubSub>
typename ReplyPubSub::type typed_call(int domain_id, const std::string& service,
                                      const typename RequestPubSub::type& request, std::chrono::milliseconds timeout) {
  stap::dds::ParticipantOptions participant_options;
  participant_options.name = "stapctl";
  participant_options.domain_id = domain_id;
  auto participant = std::make_shared<stap::dds::Participant>(participant_options);
  stap::dds::ServiceClient<RequestPubSub, ReplyPubSub> client(participant, service);
  return client.call(request, stap::dds::CallOptions{timeout, std::chrono::milliseconds(1000)});
}

}  // namespace stapctl
