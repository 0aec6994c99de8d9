#pragma once

// Shared by the stap_dds tests. Every test uses its own DDS domain so that `ctest -j` runs them side by side
// without cross-talk; domains are assigned per test in each file (this package uses 10-69).

#include <chrono>
#include <memory>
#include <string>

#include "stap_dds/participant.hpp"

namespace stap::dds::testing {

using namespace std::chrono_literals;

inline std::shared_ptr<Participant> make_participant(int domain, const std::string& name = "test") {
  ParticipantOptions options;
  options.domain_id = domain;
  options.name = name;
  return std::make_shared<Participant>(options);
}

}  // namespace stap::dds::testing
