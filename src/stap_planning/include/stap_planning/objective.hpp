#pragma once

/// @file
/// Scoring a batch of rolled-out plans: the STAP objective Σₜ log clamp(Q_t, 1e-6, 1) (the product of
/// clipped Q-values), a lower-confidence-bound variant Σₜ log clamp(μ_t − α·σ_t, 1e-6, 1), and the SCOD-CEM
/// filter that removes the most uncertain samples of every step from the elite selection (reference §5.3).

#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_nn/rollout.hpp"

namespace stap::planning {

/// Scores at or below this are "removed" (never an elite, never returned while any other sample exists).
inline constexpr double kRemovedScore = -1e30;

struct ObjectiveConfig {
  /// "product": Σ log clamp(min-Q); "lcb": Σ log clamp(mean − lcb_alpha·std) (needs uncertainty).
  std::string kind = "product";
  double lcb_alpha = 1.0;
  /// SCOD-CEM: per step, the this-many samples with the highest Q std are removed (0: off; needs
  /// uncertainty). The reference removes num_filter_per_step × 4T.
  int uncertainty_filter_per_step = 0;

  bool needs_uncertainty() const { return kind == "lcb" || uncertainty_filter_per_step > 0; }

  template <class Archive>
  void serialize(Archive& a) {
    a.field("kind", kind, "objective", stap::config::Choices{"product", "lcb"});
    a.field("lcb_alpha", lcb_alpha, "weight of the std in the lower confidence bound", stap::config::Range{0.0, 100.0});
    a.field("uncertainty_filter_per_step", uncertainty_filter_per_step,
            "samples with the highest Q std removed per step (SCOD-CEM)", stap::config::Range{0, 1000000});
  }
};

/// Fills `scores[b]` for the `batch` samples of `rollout` (q_mean, q_std and log_success [T, B] as
/// nn::RolloutResult lays them out). `scratch` is reused between calls.
void score_rollout(const ObjectiveConfig& config, const nn::RolloutResult& rollout, Eigen::Index horizon,
                   Eigen::Index batch, std::vector<double>& scores, std::vector<int>& scratch);

}  // namespace stap::planning
