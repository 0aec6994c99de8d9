#pragma once

/// @file
/// Where Place puts the end effector over its target, shared by the primitive (primitives.cpp) and by samplers
/// that must know which of their actions land inside the workspace (stap_data's dataset sampler).

#include <Eigen/Core>

#include "stap_core/geometry.hpp"
#include "stap_core/object_state.hpp"

namespace stap::sim {

/// The world x-y of the end effector for Place's action x, y ∈ [−1, 1] over `target` standing at
/// `target_pose`: the table's reachable band x ∈ [0.28, 0.70], y ∈ ±0.449 (the reference overrides the table's
/// bounding box with it), any other target's top, its local extents mapped linearly from [−1, 1] and turned by
/// its pose.
Eigen::Vector2d place_position_xy(const SceneObject& target, const Pose& target_pose, double x, double y);

/// Whether the primitives' workspace check admits a pose at world x-y `xy`: x ≥ `workspace_x_min` and a
/// distance from the robot base below `workspace_radius` (SimulationConfig's fields of those names).
bool workspace_admits(const Eigen::Vector2d& xy, double workspace_x_min, double workspace_radius);

}  // namespace stap::sim
