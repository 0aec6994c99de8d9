#pragma once

/// @file
/// Γ: the row orderings that turn an observation into a policy or dynamics state (reference §2), and the
/// flattened, normalised 96-D vectors the networks consume.
///
/// Row indices are observation rows: 0 is the end effector, object i of the scene is row i + 1
/// (find_object_row). An "argument row list" names a skill's object arguments in argument order, e.g.
/// pull(blue_box, hook) → {row(blue_box), row(hook)}.

#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stap_core/normalization.hpp"
#include "stap_core/object_state.hpp"
#include "stap_core/observation.hpp"

namespace stap {

/// A flattened normalised state: row k of the reordered observation occupies [12k, 12k + 12).
using StateVector = Eigen::Matrix<float, 1, kStateDimension>;

/// Observation row of the object called `name` (object index + 1).
/// @throws NotFoundError (a std::invalid_argument) if no object has that name; the message lists the scene.
int find_object_row(const std::vector<SceneObject>& objects, const std::string& name);

/// The policy ordering: [0 (end effector), argument rows in order, the other object rows 1..num_object_rows
/// in ascending order — shuffled uniformly when `shuffle_rng` is non-null —, then the empty rows
/// num_object_rows + 1 .. 7 in order]. Always kMaxObjects entries, a permutation of 0..7.
/// Only the "shuffle range" [1 + argument_rows.size(), 1 + num_object_rows) is ever permuted. The shuffle is
/// a Fisher–Yates written here (not std::shuffle), so a seed gives the same order with every standard library.
/// @param num_object_rows number of scene objects (rows 1..num_object_rows are real), 0..7.
/// @throws InvalidArgumentError (a std::invalid_argument) if num_object_rows is out of range, or an argument
///         row is outside [1, num_object_rows] or repeated.
std::vector<int> policy_row_order(int num_object_rows, const std::vector<int>& argument_rows,
                                  std::mt19937_64* shuffle_rng);

/// The dynamics ordering: policy_row_order without shuffling.
std::vector<int> dynamics_row_order(int num_object_rows, const std::vector<int>& argument_rows);

/// Policy state Γ(s): reorder by policy_row_order (num_object_rows = count_object_rows(observation)),
/// normalise, flatten. Pass a generator to shuffle the non-argument objects (the reference does so on every
/// encode, training and planning alike), or nullptr for a fixed order.
/// @throws InvalidArgumentError as policy_row_order.
StateVector encode_policy_state(const Observation& observation, const std::vector<int>& argument_rows,
                                std::mt19937_64* shuffle_rng, const NormalizationTable& table);

/// Dynamics state: reorder by dynamics_row_order, normalise, flatten.
/// @throws InvalidArgumentError as policy_row_order.
StateVector encode_dynamics_state(const Observation& observation, const std::vector<int>& argument_rows,
                                  const NormalizationTable& table);

/// What decode_dynamics_state does besides inverting the encoding (both as the reference's planning path).
struct DynamicsDecodeOptions {
  bool clamp = true;                 ///< clamp the predicted state to [−0.5, 0.5] before unnormalising
  bool keep_static_features = true;  ///< copy shape features 6..11 from `current` (objects are rigid)
};

/// Inverse of encode_dynamics_state for a predicted next state: un-permutes the rows back to scene order,
/// unnormalises the real rows and zeroes the empty ones. `current` is the observation the prediction started
/// from; it fixes the object count and (with keep_static_features) the shapes.
/// @throws InvalidArgumentError as policy_row_order.
Observation decode_dynamics_state(const StateVector& state, const Observation& current,
                                  const std::vector<int>& argument_rows, const NormalizationTable& table,
                                  const DynamicsDecodeOptions& options = {});

}  // namespace stap
