#pragma once

/// @file
/// The one normalisation of the state vector (reference §2): every feature f with range [low, high] maps to
/// (f − mid) / (high − low), mid = (low + high) / 2, so in-range values land in [−0.5, 0.5]. Training,
/// planning and the servers all use this table; a model file records which table (and empty-row rule) it
/// was trained with.
///
/// Empty rows. The reference encoder (stap/networks/encoders/table_env.py) normalises *all eight* rows, so
/// an empty (all-zero) row becomes the constant vector (0 − mid) / range, e.g. x → −0.25, box size → −0.5.
/// STAP-C++ defaults to EmptyRows::kZero instead: empty slots stay exactly zero after normalisation, which
/// keeps "no object" a clean, table-independent signal and makes unused slots bit-identical whatever the
/// table. EmptyRows::kLikeReference reproduces the reference encoding bit for bit, for models trained by
/// the Python code. Real rows (the end effector and every object, the table included) are normalised in
/// both modes, so e.g. the end effector's zero box size becomes −0.5 as in the reference.
///
/// Values are not clamped: out-of-range features (the rack's 0.22 × 0.32 footprint under the paper-era
/// table) fall outside [−0.5, 0.5], as in the reference.

#include <array>

#include <Eigen/Core>

#include "stap_core/object_state.hpp"
#include "stap_core/observation.hpp"

namespace stap {

/// A normalised observation, float32 as the networks consume it.
using NormalizedObservation = Eigen::Matrix<float, kMaxObjects, kObjectFeatures, Eigen::RowMajor>;

/// How rows past the last object are encoded (see the file comment).
enum class EmptyRows {
  kZero,           ///< empty rows are all zero after normalisation (default)
  kLikeReference,  ///< empty rows are normalised like real rows, as the Python reference does
};

/// Per-feature ranges. Precondition for every use: high[i] > low[i].
struct NormalizationTable {
  std::array<double, kObjectFeatures> low{};
  std::array<double, kObjectFeatures> high{};
  EmptyRows empty_rows = EmptyRows::kZero;

  /// The reference HEAD ranges: x [−0.3, 0.9], y [−0.5, 0.5], z [−0.1, 0.5], axis-angle [−π, π],
  /// box_size x, y [0, 0.4], box_size z [0, 0.2], head_length [0, 0.3], handle_length [0, 0.5],
  /// handle_y [−1, 1].
  static NormalizationTable head();

  /// As head() but box_size x, y in [0, 0.1] (the paper-era commit 9b6e518).
  static NormalizationTable paper_era();

  /// (low + high) / 2 of feature i.
  double mid(int feature) const;
  /// high − low of feature i.
  double range(int feature) const;
};

/// Normalises rows 0..count_object_rows(observation); the remaining rows follow `table.empty_rows`.
NormalizedObservation normalize(const Observation& observation, const NormalizationTable& table);

/// Normalises the first `num_real_rows` rows (end effector included); the rest follow `table.empty_rows`.
/// @throws InvalidArgumentError (a std::invalid_argument) unless 1 ≤ num_real_rows ≤ kMaxObjects.
NormalizedObservation normalize(const Observation& observation, const NormalizationTable& table,
                                int num_real_rows);

/// Inverse of normalize for the first `num_real_rows` rows; the remaining rows come back all zero, whatever
/// they hold (as the reference's dynamics decode zeroes non-existent objects).
/// @throws InvalidArgumentError unless 1 ≤ num_real_rows ≤ kMaxObjects.
Observation unnormalize(const NormalizedObservation& normalized, const NormalizationTable& table,
                        int num_real_rows);

}  // namespace stap
