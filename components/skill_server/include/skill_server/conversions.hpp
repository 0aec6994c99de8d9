#pragma once

/// Conversions between skill_server's messages and the library's state types, with the validation that keeps
/// bad input out of the networks: every reader throws stap::InvalidArgumentError naming the field.

#include <string>
#include <vector>

#include "stap_core/observation.hpp"
#include "stap_interfaces/msg/World.h"
#include "stap_nn/skill_library.hpp"

namespace skill_server {

/// A validated WorldState as the networks see it: rows = end effector, then the objects in order.
struct Scene {
  stap::Observation observation = stap::Observation::Zero();
  int num_object_rows = 0;
  stap::msg::WorldState message;  ///< the request's state (names and kinds for the replies)
};

/// @throws stap::InvalidArgumentError: more than 7 objects, empty or duplicate names, unknown kinds,
///         non-finite numbers, negative sizes.
Scene scene_from_message(const stap::msg::WorldState& state, const std::string& field);

/// The observation rows of a call's arguments. @throws stap::InvalidArgumentError for a count outside the
/// signature, an unknown or repeated object.
std::vector<int> argument_rows(const Scene& scene, const stap::msg::SkillCall& call,
                               const stap::nn::SkillSignature& signature, const std::string& field);

/// `observation` (same objects as `scene`) as a WorldState carrying the scene's names and kinds.
stap::msg::WorldState to_world_state(const Scene& scene, const stap::Observation& observation);

}  // namespace skill_server
