#include <atomic>

#include <unistd.h>

#include "stap_dds/service_client.hpp"

namespace stap::dds {

std::string make_client_id(const Participant& participant) {
  // The participant's GUID prefix is unique on the network; the counter separates clients of one participant.
  static std::atomic<uint64_t> counter{0};
  return participant.guid_prefix() + "." + std::to_string(++counter);
}

}  // namespace stap::dds
