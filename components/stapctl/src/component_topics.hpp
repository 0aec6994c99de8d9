#pragma once

// `stapctl topics --component TYPE[=NAME]...`: the topics components publish and subscribe, read from the
// components themselves rather than from a table, so that DDS Security permissions
// (launch_scripts/security.sh) follow the code.

#include <set>
#include <string>
#include <vector>

namespace stapctl {

struct ComponentTopics {
  std::set<std::string> publish;    ///< topic names, or patterns ("rq/stap/sim/*") for the services it calls
  std::set<std::string> subscribe;
};

/// Creates each component (TYPE from lib<package>_components.so, as stap_container does) on one participant of
/// `domain_id`, configures it (every component creates its services, publishers and subscriptions there;
/// none is activated, so any stray request is refused: UNAVAILABLE "is starting"), and reads the topics of every
/// writer and reader of that participant. A component calls services lazily, at request time; what it calls
/// is declared by its parameters whose names end in `_service`: a component name V gives `rq/stap/V/*` to
/// publish and `rr/stap/V/*` and `rt/stap/V/*` (the served component's state) to subscribe; a service name
/// (with a '/') gives its request and reply topics only.
/// @throws std::invalid_argument for an unknown type or library, std::runtime_error when a component fails
///         to configure (its message).
ComponentTopics component_topics(const std::vector<std::string>& specs, const std::string& parameter_file,
                                 int domain_id);

}  // namespace stapctl
