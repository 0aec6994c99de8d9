#pragma once

// Internal: the four primitives as sequences of Episode motions and checks (reference §3).

#include <array>

#include "episode.hpp"

namespace stap::sim::detail {

/// Argument object indices of a validated call (−1 when absent).
struct PrimitiveArguments {
  int first = -1;   // Pick/Place: obj; Pull/Push: target
  int second = -1;  // Pick: support; Place: target; Pull/Push: hook
  int third = -1;   // Push: rack (optional)
};

/// Each runs the primitive with already-scaled parameters; failures are recorded in the episode.
void run_pick(Episode& episode, const PrimitiveArguments& args, const std::array<double, 4>& scaled);
void run_place(Episode& episode, const PrimitiveArguments& args, const std::array<double, 4>& scaled);
void run_pull(Episode& episode, const PrimitiveArguments& args, const std::array<double, 4>& scaled);
void run_push(Episode& episode, const PrimitiveArguments& args, const std::array<double, 4>& scaled);

/// True when the xy footprints (oriented rectangles from local_extents and yaw) of two objects overlap.
bool footprints_overlap(const SceneObject& a, const Pose& pose_a, const SceneObject& b, const Pose& pose_b);

}  // namespace stap::sim::detail
