#pragma once

#include <string>

#include "stap_core/environment.hpp"
#include "stap_sim/primitive.hpp"

namespace stap::sim {

/// The primitive action of a policy's action vector, every component checked.
/// @param context  prefixes the error message (e.g. the step), may be empty.
/// @throws InvalidArgumentError naming the first component that is NaN, infinite or outside [-1, 1].
Action checked_action(const ActionVector& action, const std::string& context = {});

/// The policy's action vector of a primitive action (no check: a sampler's actions are in range by construction).
ActionVector to_action_vector(const Action& action);

/// "reason: message" of a failed primitive (the reason alone when there is no message); empty on success.
std::string failure_text(const PrimitiveResult& result);

}  // namespace stap::sim
