#pragma once

/// @file
/// The figures a trained skill is judged by (issue "Learned skills"), on episodes never used in training:
///   - the success rate of the deterministic policy tanh(μ(s));
///   - the calibration of Q on planner-like actions: the policy mean plus N(0, σ²) noise in normalised units,
///     clipped to [−1, 1] (as the planner's CEM samples around the policy), where failures are common:
///     expected calibration error over equal-width bins and AUROC of Q as a success classifier.
///
/// Test episodes come from their own random stream of the run's seed (kTestEpisodeStream), disjoint from
/// the trainer's warm-up/training (1) and periodic-evaluation (2) streams: reset(derive_seed(seed, 5, j)).
/// Both measurements use the same test scenes; the noise comes from stream 6.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_core/environment.hpp"
#include "stap_nn/json_values.hpp"
#include "stap_nn/sac.hpp"

namespace stap::nn {

inline constexpr std::uint64_t kTestEpisodeStream = 5;
inline constexpr std::uint64_t kTestNoiseStream = 6;

struct SkillEvaluationConfig {
  int episodes = 1000;         ///< test episodes per measurement
  double planner_noise = 0.3;  ///< σ of the planner-like action noise (normalised units)
  int calibration_bins = 10;   ///< equal-width bins of the ECE

  template <class Archive>
  void serialize(Archive& a) {
    using config::Range;
    a.field("episodes", episodes, "test episodes per measurement (never used in training)", Range(0, 1e7));
    a.field("planner_noise", planner_noise, "sigma of the planner-like action noise, normalised units",
            Range(0, 2));
    a.field("calibration_bins", calibration_bins, "equal-width bins of the expected calibration error",
            Range(1, 1000));
  }
};

/// How well predicted success probabilities match binary outcomes.
struct CalibrationMetrics {
  int samples = 0;
  double success_rate = 0;  ///< mean outcome
  double mean_q = 0;
  double ece = 0;           ///< Σ_bins (n_b / N)·|mean Q_b − mean outcome_b|
  double auroc = 0;         ///< P(Q of a success > Q of a failure), ties ½; NaN with one class only
  double brier = 0;         ///< mean (Q − outcome)²
};

/// @throws stap::InvalidArgumentError if the sizes differ, bins < 1 or a prediction is outside [0, 1].
CalibrationMetrics calibration_metrics(const std::vector<double>& predictions, const std::vector<double>& outcomes,
                                       int bins);
/// Expected calibration error alone (see CalibrationMetrics::ece).
double expected_calibration_error(const std::vector<double>& predictions, const std::vector<double>& outcomes,
                                  int bins);
/// Area under the ROC curve by the rank-sum statistic (ties averaged); NaN when one class is absent.
double auroc(const std::vector<double>& predictions, const std::vector<double>& outcomes);

struct SkillEvaluation {
  int episodes = 0;
  double success_rate = 0;               ///< deterministic policy
  CalibrationMetrics deterministic;      ///< Q at the deterministic actions
  CalibrationMetrics planner_like;       ///< Q at the noisy actions: the calibration figures
  double planner_noise = 0;
  /// Failures of the deterministic policy by reason: the text of SkillStepResult::failure up to its first
  /// ':' (for the simulator, the FailureReason name, e.g. "out_of_workspace").
  std::map<std::string, int> failures;
  double seconds = 0;
  Json to_json() const;
};

/// Runs both measurements (2 × config.episodes episodes). Deterministic for (agent, environment, config,
/// seed); does not change the agent.
SkillEvaluation evaluate_skill(SacAgent& agent, SkillEnvironment& environment, const SkillEvaluationConfig& config,
                               std::uint64_t seed);

}  // namespace stap::nn
