#include "stap_planning/objective.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace stap::planning {

void score_rollout(const ObjectiveConfig& config, const nn::RolloutResult& rollout, Eigen::Index horizon,
                   Eigen::Index batch, std::vector<double>& scores, std::vector<int>& scratch) {
  scores.resize(static_cast<std::size_t>(batch));
  if (config.kind == "lcb") {
    for (Eigen::Index b = 0; b < batch; ++b) {
      double s = 0.0;
      for (Eigen::Index t = 0; t < horizon; ++t) {
        const double bound = rollout.q_mean(t, b) - config.lcb_alpha * rollout.q_std(t, b);
        s += std::log(std::clamp(bound, 1e-6, 1.0));
      }
      scores[static_cast<std::size_t>(b)] = s;
    }
  } else {
    for (Eigen::Index b = 0; b < batch; ++b) scores[static_cast<std::size_t>(b)] = rollout.log_success[b];
  }
  const Eigen::Index drop = std::min<Eigen::Index>(config.uncertainty_filter_per_step, batch - 1);
  if (drop <= 0) return;
  // Per step, the `drop` samples with the largest std leave the selection (their union, as SCOD-CEM does);
  // at least one sample always survives so that the planner still returns a plan.
  scratch.resize(static_cast<std::size_t>(batch));
  for (Eigen::Index t = 0; t < horizon; ++t) {
    std::iota(scratch.begin(), scratch.end(), 0);
    std::nth_element(scratch.begin(), scratch.begin() + drop, scratch.end(),
                     [&](int a, int b) { return rollout.q_std(t, a) > rollout.q_std(t, b); });
    for (Eigen::Index i = 0; i < drop; ++i) scores[static_cast<std::size_t>(scratch[static_cast<std::size_t>(i)])] = kRemovedScore;
  }
  if (std::all_of(scores.begin(), scores.end(), [](double s) { return s <= kRemovedScore; })) {
    for (Eigen::Index b = 0; b < batch; ++b) scores[static_cast<std::size_t>(b)] = rollout.log_success[b];
  }
}

}  // namespace stap::planning
