#include "stap_core/policy_state.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "stap_core/errors.hpp"

namespace stap {
namespace {

// Largest |coefficient|, by a plain loop: GCC 12 with -march=native (AVX-512) reports false
// "may be used uninitialised" warnings inside Eigen's vectorised reductions of fixed-size matrices.
template <typename Derived>
double max_abs(const Eigen::MatrixBase<Derived>& m) {
  double largest = 0.0;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) largest = std::max(largest, std::abs(static_cast<double>(m(r, c))));
  }
  return largest;
}

bool is_permutation_of_rows(const std::vector<int>& order) {
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < kMaxObjects; ++i) {
    if (sorted[i] != i) return false;
  }
  return static_cast<int>(order.size()) == kMaxObjects;
}

// An observation whose row r carries the marker value r / 10 in every feature (the end effector and objects).
Observation marked_observation(int objects) {
  Observation observation = Observation::Zero();
  for (int row = 0; row <= objects; ++row) observation.row(row).setConstant(0.05 + 0.01 * row);
  return observation;
}

TEST(PolicyRowOrder, EndEffectorArgumentsOthersThenEmpty) {
  // [EE, table, rack, hook, blue_box, red_box]; pull(blue_box, hook) → [0, 4, 3, 1, 2, 5, 6, 7].
  EXPECT_EQ(policy_row_order(5, {4, 3}, nullptr), (std::vector<int>{0, 4, 3, 1, 2, 5, 6, 7}));
  EXPECT_EQ(dynamics_row_order(5, {4, 3}), (std::vector<int>{0, 4, 3, 1, 2, 5, 6, 7}));
  EXPECT_EQ(dynamics_row_order(0, {}), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(dynamics_row_order(7, {7}), (std::vector<int>{0, 7, 1, 2, 3, 4, 5, 6}));
}

TEST(PolicyRowOrder, ShufflesOnlyTheShuffleRange) {
  std::mt19937_64 rng(8);
  const int objects = 6;
  const std::vector<int> arguments{3, 1};
  std::set<std::vector<int>> seen;
  std::array<std::array<int, kMaxObjects>, kMaxObjects> position_counts{};
  constexpr int kDraws = 4000;
  for (int n = 0; n < kDraws; ++n) {
    const std::vector<int> order = policy_row_order(objects, arguments, &rng);
    ASSERT_TRUE(is_permutation_of_rows(order));
    EXPECT_EQ(order[0], 0);
    EXPECT_EQ(order[1], 3);
    EXPECT_EQ(order[2], 1);
    EXPECT_EQ(order[7], 7);  // the one empty row stays last
    const std::set<int> shuffled(order.begin() + 3, order.begin() + 7);
    EXPECT_EQ(shuffled, (std::set<int>{2, 4, 5, 6}));
    seen.insert(order);
    for (int k = 3; k < 7; ++k) ++position_counts[k][order[k]];
  }
  EXPECT_EQ(seen.size(), 24u);  // all 4! orders of the shuffle range occur
  // Uniform: each of the 4 rows sits at each of the 4 slots about a quarter of the time.
  for (int k = 3; k < 7; ++k) {
    for (int row : {2, 4, 5, 6}) EXPECT_NEAR(position_counts[k][row], kDraws / 4, kDraws / 16) << k << " " << row;
  }
}

TEST(PolicyRowOrder, ShuffleIsReproducibleForASeed) {
  std::mt19937_64 a(42);
  std::mt19937_64 b(42);
  for (int n = 0; n < 20; ++n) EXPECT_EQ(policy_row_order(7, {2}, &a), policy_row_order(7, {2}, &b));
}

TEST(PolicyRowOrder, RejectsBadArguments) {
  EXPECT_THROW(policy_row_order(3, {4}, nullptr), InvalidArgumentError);  // not an object row
  EXPECT_THROW(policy_row_order(3, {0}, nullptr), std::invalid_argument);  // the end effector
  EXPECT_THROW(policy_row_order(3, {2, 2}, nullptr), std::invalid_argument);
  EXPECT_THROW(policy_row_order(8, {}, nullptr), std::invalid_argument);
  EXPECT_THROW(policy_row_order(-1, {}, nullptr), std::invalid_argument);
}

TEST(FindObjectRow, IsObjectIndexPlusOne) {
  const std::vector<SceneObject> scene{{"table", ObjectKind::kTable, {}}, {"hook", ObjectKind::kHook, {}},
                                       {"red_box", ObjectKind::kBox, {}}};
  EXPECT_EQ(find_object_row(scene, "table"), 1);
  EXPECT_EQ(find_object_row(scene, "red_box"), 3);
  EXPECT_THROW(find_object_row(scene, "shelf"), NotFoundError);
  try {
    find_object_row(scene, "blue_box");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("blue_box"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("red_box"), std::string::npos);
  }
}

TEST(EncodePolicyState, ReordersNormalisesAndFlattens) {
  const NormalizationTable table = NormalizationTable::head();
  const Observation observation = marked_observation(4);
  const StateVector state = encode_policy_state(observation, {3, 1}, nullptr, table);
  const NormalizedObservation normalized = normalize(observation, table);
  const std::vector<int> order{0, 3, 1, 2, 4, 5, 6, 7};
  for (int k = 0; k < kMaxObjects; ++k) {
    for (int f = 0; f < kObjectFeatures; ++f) {
      EXPECT_EQ(state[k * kObjectFeatures + f], normalized(order[k], f)) << k << " " << f;
    }
  }
  EXPECT_TRUE(state.tail(3 * kObjectFeatures).isZero(0.0f));
}

TEST(EncodePolicyState, ShuffledEncodingsPermuteOnlyOtherObjects) {
  const NormalizationTable table = NormalizationTable::head();
  const Observation observation = marked_observation(6);
  const StateVector fixed = encode_policy_state(observation, {2}, nullptr, table);
  std::mt19937_64 rng(9);
  bool some_differ = false;
  for (int n = 0; n < 20; ++n) {
    const StateVector shuffled = encode_policy_state(observation, {2}, &rng, table);
    EXPECT_EQ(shuffled.head(2 * kObjectFeatures), fixed.head(2 * kObjectFeatures));
    EXPECT_EQ(shuffled.tail(kObjectFeatures), fixed.tail(kObjectFeatures));
    some_differ = some_differ || shuffled != fixed;
  }
  EXPECT_TRUE(some_differ);
}

TEST(DynamicsState, DecodeInvertsEncode) {
  const NormalizationTable table = NormalizationTable::head();
  Observation observation = marked_observation(5);
  observation(2, 0) = 0.61;  // something that is not a marker
  const std::vector<int> arguments{5, 2};
  const StateVector state = encode_dynamics_state(observation, arguments, table);
  const Observation back = decode_dynamics_state(state, observation, arguments, table);
  EXPECT_LT(max_abs(back - observation), 1e-6);
}

TEST(DynamicsState, DecodeClampsKeepsShapesAndZeroesEmptyRows) {
  const NormalizationTable table = NormalizationTable::head();
  const Observation current = marked_observation(3);
  const std::vector<int> arguments{1};
  StateVector predicted = encode_dynamics_state(current, arguments, table);
  predicted[1 * kObjectFeatures + 0] = 3.0f;                       // argument row's x far out of range
  predicted[1 * kObjectFeatures + feature::kBoxSizeX] = 0.3f;      // a predicted shape change
  predicted.tail(2 * kObjectFeatures).setConstant(0.1f);           // junk in empty slots
  const Observation next = decode_dynamics_state(predicted, current, arguments, table);
  EXPECT_NEAR(next(1, 0), table.high[0], 1e-9);                    // clamped to +0.5 → x = 0.9
  EXPECT_DOUBLE_EQ(next(1, feature::kBoxSizeX), current(1, feature::kBoxSizeX));
  EXPECT_TRUE(next.bottomRows(kMaxObjects - 4).isZero(0.0));

  DynamicsDecodeOptions raw;
  raw.clamp = false;
  raw.keep_static_features = false;
  const Observation unclamped = decode_dynamics_state(predicted, current, arguments, table, raw);
  EXPECT_NEAR(unclamped(1, 0), 3.0 * table.range(0) + table.mid(0), 1e-6);
  EXPECT_NEAR(unclamped(1, feature::kBoxSizeX), 0.3 * table.range(6) + table.mid(6), 1e-6);
}

}  // namespace
}  // namespace stap
