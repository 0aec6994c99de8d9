#pragma once

/// @file
/// Set-up shared by the components' in-process tests: a client participant and components on a test's own
/// DDS domain (DESIGN §7: every test that uses DDS gets its own domain id).

#include <memory>
#include <string>

#include "stap_dds/component.hpp"
#include "stap_dds/participant.hpp"

namespace stap::dds::testing {

/// A participant called `name` on `domain`, for the client side of a test.
inline std::shared_ptr<Participant> client_participant(int domain, const std::string& name = "client") {
  ParticipantOptions options;
  options.domain_id = domain;
  options.name = name;
  return std::make_shared<Participant>(options);
}

/// The options of a component called `name` on `domain`.
inline ComponentOptions component_options(const std::string& name, int domain) {
  ComponentOptions options;
  options.name = name;
  options.participant_options.domain_id = domain;
  return options;
}

/// A component of type T called `name` on `domain` (not yet brought up).
template <class T>
std::unique_ptr<T> make_component(const std::string& name, int domain) {
  return std::make_unique<T>(component_options(name, domain));
}

}  // namespace stap::dds::testing
