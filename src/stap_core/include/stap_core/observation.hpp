#pragma once

/// @file
/// The world observation of reference §2: an 8 × 12 matrix, end effector first, then the scene objects.

#include <vector>

#include <Eigen/Core>

#include "stap_core/geometry.hpp"
#include "stap_core/object_state.hpp"

namespace stap {

/// Raw (un-normalised) observation. Row 0: end-effector pose with zero shape features. Rows 1..n: the scene
/// objects in scene order, the table included. Rows n+1..7: all zero ("empty").
using Observation = Eigen::Matrix<double, kMaxObjects, kObjectFeatures, Eigen::RowMajor>;

/// Builds the observation of a scene.
/// @throws InvalidArgumentError (a std::invalid_argument) if there are more than kMaxObjects − 1 (= 7) objects.
Observation make_observation(const Pose& end_effector, const std::vector<SceneObject>& objects);

/// Number of object rows (excluding the end-effector row): the index of the last row that is not all zero.
/// Rows are filled contiguously, and a real object never has an all-zero row (every object has a shape or,
/// like the table at (0.3, 0, −0.025), a non-zero position), so this recovers the scene's object count.
int count_object_rows(const Observation& observation);

/// The object state stored in `row` (0 = end effector). @throws std::out_of_range unless 0 ≤ row < kMaxObjects.
ObjectState object_state_at(const Observation& observation, int row);

}  // namespace stap
