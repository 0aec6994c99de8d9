#pragma once

// The id a ServiceClient puts in every request header: who is calling, and which reader its reply goes to.

#include <fastdds/rtps/common/Guid.h>

#include <optional>
#include <string>

#include "stap_dds/participant.hpp"

namespace stap::dds {

/// A client's id: its participant's GUID prefix and its reply reader's entity id ("<prefix hex>.r<entity hex>"),
/// unique on the network and naming the reader its replies go to.
std::string make_client_id(const Participant& participant, const eprosima::fastrtps::rtps::GUID_t& reply_reader);
/// The reply reader a client id of make_client_id names; nothing for an id of another form (another vendor's
/// client), whose replies then wait for any reader of the requester's participant.
std::optional<eprosima::fastrtps::rtps::GUID_t> reply_reader_of_client_id(const std::string& client_id);

}  // namespace stap::dds
