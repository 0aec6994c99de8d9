#pragma once

/// Conversions between the DDS messages of the simulator and the library types, with the validation that
/// keeps bad input out of the simulator: every function that reads a message throws
/// stap::InvalidArgumentError with a message naming the offending field.

#include "stap_core/snapshot.hpp"
#include "stap_interfaces/msg/World.h"
#include "stap_sim/primitive.hpp"

namespace sim_server {

stap::msg::ObjectState to_message(const stap::SceneObject& object);
stap::msg::WorldState to_world_state(const stap::WorldSnapshot& snapshot);
stap::msg::WorldSnapshot to_message(const stap::WorldSnapshot& snapshot);

/// @throws stap::InvalidArgumentError: unknown kind, empty or duplicate name, non-finite number, negative size,
///         more than 7 objects, a non-unit quaternion, a held object that is not in the scene.
stap::WorldSnapshot from_message(const stap::msg::WorldSnapshot& snapshot);

/// The objects of a WorldState (the end-effector row is ignored). Same validation as above.
std::vector<stap::SceneObject> objects_from_message(const stap::msg::WorldState& state);

/// @throws stap::InvalidArgumentError: empty skill, too many arguments, empty argument names, non-finite or
///         out-of-range action values. (Unknown skills and objects are the simulator's to reject.)
stap::sim::PrimitiveCall from_message(const stap::msg::SkillCall& call);

}  // namespace sim_server
