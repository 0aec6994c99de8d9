#include "stap_core/normalization.hpp"

#include <cmath>
#include <string>

#include "stap_core/errors.hpp"

namespace stap {

NormalizationTable NormalizationTable::head() {
  NormalizationTable table;
  //            x     y     z     wx     wy     wz    box x box y box z head handle handle_y
  table.low = {-0.3, -0.5, -0.1, -M_PI, -M_PI, -M_PI, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0};
  table.high = {0.9, 0.5, 0.5, M_PI, M_PI, M_PI, 0.4, 0.4, 0.2, 0.3, 0.5, 1.0};
  return table;
}

NormalizationTable NormalizationTable::paper_era() {
  NormalizationTable table = head();
  table.high[feature::kBoxSizeX] = 0.1;
  table.high[feature::kBoxSizeX + 1] = 0.1;
  return table;
}

double NormalizationTable::mid(int f) const { return 0.5 * (low[f] + high[f]); }

double NormalizationTable::range(int f) const { return high[f] - low[f]; }

namespace {

void check_real_rows(int num_real_rows) {
  if (num_real_rows < 1 || num_real_rows > kMaxObjects) {
    throw InvalidArgumentError("num_real_rows must be in [1, " + std::to_string(kMaxObjects) + "], got " +
                                std::to_string(num_real_rows));
  }
}

}  // namespace

NormalizedObservation normalize(const Observation& observation, const NormalizationTable& table) {
  return normalize(observation, table, count_object_rows(observation) + 1);
}

NormalizedObservation normalize(const Observation& observation, const NormalizationTable& table,
                                int num_real_rows) {
  check_real_rows(num_real_rows);
  const int rows_to_scale = table.empty_rows == EmptyRows::kLikeReference ? kMaxObjects : num_real_rows;
  NormalizedObservation normalized = NormalizedObservation::Zero();
  for (int f = 0; f < kObjectFeatures; ++f) {
    const double mid = table.mid(f);
    const double inverse_range = 1.0 / table.range(f);
    for (int row = 0; row < rows_to_scale; ++row) {
      normalized(row, f) = static_cast<float>((observation(row, f) - mid) * inverse_range);
    }
  }
  return normalized;
}

Observation unnormalize(const NormalizedObservation& normalized, const NormalizationTable& table,
                        int num_real_rows) {
  check_real_rows(num_real_rows);
  Observation observation = Observation::Zero();
  for (int f = 0; f < kObjectFeatures; ++f) {
    const double mid = table.mid(f);
    const double range = table.range(f);
    for (int row = 0; row < num_real_rows; ++row) {
      observation(row, f) = static_cast<double>(normalized(row, f)) * range + mid;
    }
  }
  return observation;
}

}  // namespace stap
