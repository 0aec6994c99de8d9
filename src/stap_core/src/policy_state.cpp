#include "stap_core/policy_state.hpp"

#include <algorithm>
#include <string>

#include "stap_core/errors.hpp"

namespace stap {

namespace {

// Uniform integer in [0, bound) by rejection, so the permutation does not depend on the standard library's
// distribution implementation (std::uniform_int_distribution and std::shuffle are implementation-defined).
uint64_t uniform_below(std::mt19937_64& rng, uint64_t bound) {
  const uint64_t limit = std::mt19937_64::max() - (std::mt19937_64::max() % bound);
  uint64_t draw;
  do {
    draw = rng();
  } while (draw >= limit);
  return draw % bound;
}

std::vector<int> row_order(int num_object_rows, const std::vector<int>& argument_rows, std::mt19937_64* rng) {
  if (num_object_rows < 0 || num_object_rows > kMaxObjects - 1) {
    throw InvalidArgumentError("num_object_rows must be in [0, " + std::to_string(kMaxObjects - 1) + "], got " +
                                std::to_string(num_object_rows));
  }
  std::vector<bool> used(kMaxObjects, false);
  std::vector<int> order;
  order.reserve(kMaxObjects);
  order.push_back(0);
  used[0] = true;
  for (int row : argument_rows) {
    if (row < 1 || row > num_object_rows) {
      throw InvalidArgumentError("argument row " + std::to_string(row) + " is not an object row [1, " +
                                  std::to_string(num_object_rows) + "]");
    }
    if (used[row]) throw InvalidArgumentError("argument row " + std::to_string(row) + " is repeated");
    used[row] = true;
    order.push_back(row);
  }
  const std::size_t shuffle_begin = order.size();
  for (int row = 1; row <= num_object_rows; ++row) {
    if (!used[row]) order.push_back(row);
  }
  if (rng != nullptr) {
    // Fisher–Yates over the shuffle range only.
    for (std::size_t i = order.size() - 1; i > shuffle_begin; --i) {
      const std::size_t j = shuffle_begin + uniform_below(*rng, i - shuffle_begin + 1);
      std::swap(order[i], order[j]);
    }
  }
  for (int row = num_object_rows + 1; row < kMaxObjects; ++row) order.push_back(row);
  return order;
}

StateVector encode(const Observation& observation, const std::vector<int>& order, const NormalizationTable& table,
                   int num_object_rows) {
  const NormalizedObservation normalized = normalize(observation, table, num_object_rows + 1);
  StateVector state;
  for (int k = 0; k < kMaxObjects; ++k) {
    state.segment<kObjectFeatures>(k * kObjectFeatures) = normalized.row(order[k]);
  }
  return state;
}

}  // namespace

int find_object_row(const std::vector<SceneObject>& objects, const std::string& name) {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name == name) return static_cast<int>(i) + 1;
  }
  std::string known;
  for (const auto& object : objects) known += (known.empty() ? "" : ", ") + object.name;
  throw NotFoundError("no object named '" + name + "' in the scene (objects: " + known + ")");
}

std::vector<int> policy_row_order(int num_object_rows, const std::vector<int>& argument_rows,
                                  std::mt19937_64* shuffle_rng) {
  return row_order(num_object_rows, argument_rows, shuffle_rng);
}

std::vector<int> dynamics_row_order(int num_object_rows, const std::vector<int>& argument_rows) {
  return row_order(num_object_rows, argument_rows, nullptr);
}

StateVector encode_policy_state(const Observation& observation, const std::vector<int>& argument_rows,
                                std::mt19937_64* shuffle_rng, const NormalizationTable& table) {
  const int num_object_rows = count_object_rows(observation);
  return encode(observation, row_order(num_object_rows, argument_rows, shuffle_rng), table, num_object_rows);
}

StateVector encode_dynamics_state(const Observation& observation, const std::vector<int>& argument_rows,
                                  const NormalizationTable& table) {
  const int num_object_rows = count_object_rows(observation);
  return encode(observation, row_order(num_object_rows, argument_rows, nullptr), table, num_object_rows);
}

Observation decode_dynamics_state(const StateVector& state, const Observation& current,
                                  const std::vector<int>& argument_rows, const NormalizationTable& table,
                                  const DynamicsDecodeOptions& options) {
  const int num_object_rows = count_object_rows(current);
  const std::vector<int> order = row_order(num_object_rows, argument_rows, nullptr);
  // Undo the permutation: state row k holds observation row order[k]. Real rows come first in every order,
  // so rows 0..num_object_rows of the scene-ordered matrix are exactly the real ones.
  NormalizedObservation scene_ordered = NormalizedObservation::Zero();
  for (int k = 0; k < kMaxObjects; ++k) {
    scene_ordered.row(order[k]) = state.segment<kObjectFeatures>(k * kObjectFeatures);
  }
  if (options.clamp) {
    // A plain loop: GCC 12 with -march=native (AVX-512) flags Eigen's vectorised scalar cwiseMax/Min as
    // "maybe uninitialised" (a false positive inside the intrinsics headers).
    for (int i = 0; i < scene_ordered.size(); ++i) {
      scene_ordered.data()[i] = std::clamp(scene_ordered.data()[i], -0.5f, 0.5f);
    }
  }
  Observation next = unnormalize(scene_ordered, table, num_object_rows + 1);
  if (options.keep_static_features) {
    const int num_static = kObjectFeatures - feature::kFirstStatic;
    next.block(0, feature::kFirstStatic, num_object_rows + 1, num_static) =
        current.block(0, feature::kFirstStatic, num_object_rows + 1, num_static);
  }
  return next;
}

}  // namespace stap
