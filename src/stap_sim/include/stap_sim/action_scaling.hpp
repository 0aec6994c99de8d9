#pragma once

/// @file
/// The per-primitive action ranges of reference §3 (table/primitive_actions.py) and the linear map between
/// normalised actions in [−1, 1] and primitive parameters.
///
/// | primitive | dim 0            | dim 1             | dim 2           | dim 3 (θ)      |
/// |-----------|------------------|-------------------|-----------------|----------------|
/// | Pick      | x ∈ [−0.2, 0.2]  | y ∈ [−0.1, 0.1]   | z ∈ [−0.05, 0.05] | [−π/4, 3π/4] |
/// | Place     | x ∈ [−1, 1]      | y ∈ [−1, 1]       | z ∈ [0, 0.1]    | [−π/4, 3π/4]   |
/// | Pull      | r_reach [−0.2, 0]| r_pull [−0.4, −0.1] | y ∈ [−0.05, 0.05] | [−π/2, π/2] |
/// | Push      | r_reach [−0.4, −0.2] | r_push [0.1, 0.4] | y ∈ [−0.05, 0.05] | [−π/2, π/2] |

#include <array>

#include "stap_sim/primitive.hpp"

namespace stap::sim {

/// Lower and upper bounds of the scaled parameters of `skill`.
struct ActionRange {
  std::array<double, 4> low;
  std::array<double, 4> high;
};
const ActionRange& action_range(Skill skill);

/// Maps a normalised action onto the skill's ranges: low + (a + 1)/2 · (high − low).
/// Precondition: every component in [−1, 1] (not checked here; Simulator::execute validates).
std::array<double, 4> scale_action(Skill skill, const Action& normalized);

/// Inverse of scale_action (no clamping).
Action normalize_action(Skill skill, const std::array<double, 4>& scaled);

/// True when every component is finite and within [−1, 1].
bool is_valid_action(const Action& action);

}  // namespace stap::sim
