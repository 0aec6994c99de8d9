#include "stap_core/normalization.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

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

// A random observation with `objects` real object rows, every feature inside the table's ranges.
Observation random_in_range(const NormalizationTable& table, int objects, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Observation observation = Observation::Zero();
  for (int row = 0; row <= objects; ++row) {
    for (int f = 0; f < kObjectFeatures; ++f) observation(row, f) = table.low[f] + unit(rng) * table.range(f);
  }
  return observation;
}

TEST(Normalization, HeadTableIsTheReference) {
  const NormalizationTable table = NormalizationTable::head();
  EXPECT_DOUBLE_EQ(table.low[0], -0.3);
  EXPECT_DOUBLE_EQ(table.high[0], 0.9);
  EXPECT_DOUBLE_EQ(table.low[1], -0.5);
  EXPECT_DOUBLE_EQ(table.high[2], 0.5);
  EXPECT_DOUBLE_EQ(table.low[2], -0.1);
  for (int f = 3; f < 6; ++f) {
    EXPECT_DOUBLE_EQ(table.low[f], -M_PI);
    EXPECT_DOUBLE_EQ(table.high[f], M_PI);
  }
  EXPECT_DOUBLE_EQ(table.high[6], 0.4);
  EXPECT_DOUBLE_EQ(table.high[7], 0.4);
  EXPECT_DOUBLE_EQ(table.high[8], 0.2);
  EXPECT_DOUBLE_EQ(table.high[9], 0.3);
  EXPECT_DOUBLE_EQ(table.high[10], 0.5);
  EXPECT_DOUBLE_EQ(table.low[11], -1.0);
  EXPECT_DOUBLE_EQ(table.high[11], 1.0);
  EXPECT_EQ(table.empty_rows, EmptyRows::kZero);
  const NormalizationTable old = NormalizationTable::paper_era();
  EXPECT_DOUBLE_EQ(old.high[6], 0.1);
  EXPECT_DOUBLE_EQ(old.high[7], 0.1);
  EXPECT_DOUBLE_EQ(old.high[8], 0.2);
}

TEST(Normalization, InRangeValuesLandInHalfUnitBox) {
  const NormalizationTable table = NormalizationTable::head();
  std::mt19937_64 rng(4);
  for (int n = 0; n < 100; ++n) {
    const NormalizedObservation normalized = normalize(random_in_range(table, 5, rng), table);
    EXPECT_LE(max_abs(normalized), 0.5);
  }
  // The bounds themselves map to ±0.5 and the mid to 0.
  Observation bounds = Observation::Zero();
  for (int f = 0; f < kObjectFeatures; ++f) {
    bounds(0, f) = table.low[f];
    bounds(1, f) = table.high[f];
    bounds(2, f) = table.mid(f);
  }
  const NormalizedObservation normalized = normalize(bounds, table);
  for (int f = 0; f < kObjectFeatures; ++f) {
    EXPECT_FLOAT_EQ(normalized(0, f), -0.5f);
    EXPECT_FLOAT_EQ(normalized(1, f), 0.5f);
    EXPECT_NEAR(normalized(2, f), 0.0f, 1e-7);
  }
}

TEST(Normalization, EmptyRowsStayZeroByDefault) {
  const NormalizationTable table = NormalizationTable::head();
  std::mt19937_64 rng(5);
  const Observation observation = random_in_range(table, 3, rng);
  const NormalizedObservation normalized = normalize(observation, table);
  EXPECT_TRUE(normalized.bottomRows(kMaxObjects - 4).isZero(0.0f));
  EXPECT_FALSE(normalized.row(3).isZero(0.0f));
}

TEST(Normalization, ReferenceModeNormalisesEmptyRowsToo) {
  // As stap/networks/encoders/table_env.py: (0 − mid) / range on every row.
  NormalizationTable table = NormalizationTable::head();
  table.empty_rows = EmptyRows::kLikeReference;
  std::mt19937_64 rng(6);
  const NormalizedObservation normalized = normalize(random_in_range(table, 2, rng), table);
  for (int row = 3; row < kMaxObjects; ++row) {
    EXPECT_FLOAT_EQ(normalized(row, 0), -0.25f);  // x: (0 − 0.3) / 1.2
    EXPECT_FLOAT_EQ(normalized(row, 1), 0.0f);
    EXPECT_FLOAT_EQ(normalized(row, 6), -0.5f);
    EXPECT_FLOAT_EQ(normalized(row, 11), 0.0f);
  }
}

TEST(Normalization, RealRowsWithZeroShapeAreStillNormalised) {
  // The end effector's zero box size is a real feature: −0.5, as in the reference.
  const NormalizationTable table = NormalizationTable::head();
  Observation observation = Observation::Zero();
  observation(0, 0) = 0.4;
  observation(0, 2) = 0.4;
  const NormalizedObservation normalized = normalize(observation, table);
  EXPECT_FLOAT_EQ(normalized(0, feature::kBoxSizeX), -0.5f);
  EXPECT_FLOAT_EQ(normalized(0, 0), static_cast<float>((0.4 - 0.3) / 1.2));
}

TEST(Normalization, RoundTrip) {
  for (const NormalizationTable& table : {NormalizationTable::head(), NormalizationTable::paper_era()}) {
    std::mt19937_64 rng(7);
    for (int n = 0; n < 100; ++n) {
      const int objects = n % kMaxObjects;
      const Observation observation = random_in_range(table, objects, rng);
      const Observation back = unnormalize(normalize(observation, table), table, objects + 1);
      // float32 in between: relative 6e-8 of the 2π range.
      EXPECT_LT(max_abs(back - observation), 1e-6);
      EXPECT_TRUE(back.bottomRows(kMaxObjects - objects - 1).isZero(0.0));
    }
  }
}

TEST(Normalization, PaperEraPutsTheRackOutOfRange) {
  Observation observation = Observation::Zero();
  observation(1, 0) = 0.44;
  observation(1, feature::kBoxSizeX) = 0.22;
  observation(1, feature::kBoxSizeX + 1) = 0.32;
  const NormalizedObservation old = normalize(observation, NormalizationTable::paper_era());
  EXPECT_GT(old(1, feature::kBoxSizeX + 1), 0.5f);  // not clamped, as in the reference
  const NormalizedObservation head = normalize(observation, NormalizationTable::head());
  EXPECT_LE(head(1, feature::kBoxSizeX + 1), 0.5f);
}

TEST(Normalization, RejectsBadRowCounts) {
  const NormalizationTable table = NormalizationTable::head();
  EXPECT_THROW(normalize(Observation::Zero(), table, 0), std::invalid_argument);
  EXPECT_THROW(normalize(Observation::Zero(), table, 9), std::invalid_argument);
  EXPECT_THROW(unnormalize(NormalizedObservation::Zero(), table, 0), std::invalid_argument);
}

}  // namespace
}  // namespace stap
