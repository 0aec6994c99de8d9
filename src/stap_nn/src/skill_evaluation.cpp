#include "stap_nn/skill_evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "stap_core/errors.hpp"
#include "stap_nn/random.hpp"

namespace stap::nn {
namespace {

void check_inputs(const std::vector<double>& predictions, const std::vector<double>& outcomes) {
  if (predictions.size() != outcomes.size()) {
    throw InvalidArgumentError("calibration: " + std::to_string(predictions.size()) + " predictions but " +
                               std::to_string(outcomes.size()) + " outcomes");
  }
  for (double p : predictions) {
    if (!(p >= 0.0 && p <= 1.0)) throw InvalidArgumentError("calibration: prediction " + std::to_string(p) + " is not in [0, 1]");
  }
}

Json calibration_json(const CalibrationMetrics& m) {
  Json j = Json::object();
  j["samples"] = m.samples;
  j["success_rate"] = m.success_rate;
  j["mean_q"] = m.mean_q;
  j["ece"] = m.ece;
  j["auroc"] = m.auroc;
  j["brier"] = m.brier;
  return j;
}

}  // namespace

double expected_calibration_error(const std::vector<double>& predictions, const std::vector<double>& outcomes,
                                  int bins) {
  check_inputs(predictions, outcomes);
  if (bins < 1) throw InvalidArgumentError("calibration: bins must be at least 1");
  if (predictions.empty()) return 0.0;
  std::vector<double> q_sum(static_cast<std::size_t>(bins), 0.0), y_sum(q_sum), count(q_sum);
  for (std::size_t i = 0; i < predictions.size(); ++i) {
    // Bin b holds [b/B, (b+1)/B); 1.0 goes into the last bin.
    const int b = std::min(bins - 1, static_cast<int>(predictions[i] * bins));
    q_sum[static_cast<std::size_t>(b)] += predictions[i];
    y_sum[static_cast<std::size_t>(b)] += outcomes[i];
    count[static_cast<std::size_t>(b)] += 1;
  }
  double ece = 0.0;
  for (std::size_t b = 0; b < q_sum.size(); ++b) {
    if (count[b] > 0) ece += std::fabs(q_sum[b] - y_sum[b]);  // = n_b · |mean_q_b − mean_y_b|
  }
  return ece / static_cast<double>(predictions.size());
}

double auroc(const std::vector<double>& predictions, const std::vector<double>& outcomes) {
  check_inputs(predictions, outcomes);
  const std::size_t n = predictions.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return predictions[a] < predictions[b]; });
  // Mann–Whitney U: the sum of the (tie-averaged, 1-based) ranks of the positives.
  double positive_rank_sum = 0.0, positives = 0.0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && predictions[order[j]] == predictions[order[i]]) ++j;
    const double rank = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));
    for (std::size_t k = i; k < j; ++k) {
      if (outcomes[order[k]] > 0.5) {
        positive_rank_sum += rank;
        positives += 1;
      }
    }
    i = j;
  }
  const double negatives = static_cast<double>(n) - positives;
  if (positives == 0 || negatives == 0) return std::numeric_limits<double>::quiet_NaN();
  return (positive_rank_sum - positives * (positives + 1) / 2) / (positives * negatives);
}

CalibrationMetrics calibration_metrics(const std::vector<double>& predictions, const std::vector<double>& outcomes,
                                       int bins) {
  CalibrationMetrics m;
  m.samples = static_cast<int>(predictions.size());
  m.ece = expected_calibration_error(predictions, outcomes, bins);
  m.auroc = auroc(predictions, outcomes);
  if (predictions.empty()) return m;
  for (std::size_t i = 0; i < predictions.size(); ++i) {
    m.mean_q += predictions[i];
    m.success_rate += outcomes[i];
    m.brier += (predictions[i] - outcomes[i]) * (predictions[i] - outcomes[i]);
  }
  const double n = static_cast<double>(predictions.size());
  m.mean_q /= n;
  m.success_rate /= n;
  m.brier /= n;
  return m;
}

Json SkillEvaluation::to_json() const {
  Json j = Json::object();
  j["episodes"] = episodes;
  j["success_rate"] = success_rate;
  j["planner_noise"] = planner_noise;
  j["deterministic"] = calibration_json(deterministic);
  j["planner_like"] = calibration_json(planner_like);
  Json f = Json::object();
  for (const auto& [reason, count] : failures) f[reason] = count;
  j["failures"] = f;
  j["seconds"] = seconds;
  return j;
}

SkillEvaluation evaluate_skill(SacAgent& agent, SkillEnvironment& environment, const SkillEvaluationConfig& config,
                               std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  SkillEvaluation result;
  result.episodes = config.episodes;
  result.planner_noise = config.planner_noise;
  Rng noise_rng(derive_seed(seed, kTestNoiseStream, 0));
  std::vector<double> q_det, y_det, q_noisy, y_noisy;
  MatrixF state(1, kStateDimension), action, q;
  for (int j = 0; j < config.episodes; ++j) {
    const std::uint64_t episode_seed = derive_seed(seed, kTestEpisodeStream, static_cast<std::uint64_t>(j));
    for (int noisy = 0; noisy < 2; ++noisy) {
      const SkillObservation obs = environment.reset(episode_seed);
      state.row(0) = obs.policy_state;
      agent.act(state, true, nullptr, action);
      if (noisy) {
        for (Eigen::Index i = 0; i < action.cols(); ++i) {
          const double a = action(0, i) + config.planner_noise * standard_normal(noise_rng);
          action(0, i) = static_cast<float>(std::clamp(a, -1.0, 1.0));
        }
      }
      agent.q_values(state, action, q);
      const SkillStepResult step = environment.step(action.row(0));
      const double reward = step.reward;
      if (!noisy && reward < 0.5) {
        const std::string reason = step.failure.substr(0, step.failure.find(':'));
        result.failures[reason.empty() ? "unknown" : reason] += 1;
      }
      (noisy ? q_noisy : q_det).push_back(q(0, 0));
      (noisy ? y_noisy : y_det).push_back(reward);
    }
  }
  result.deterministic = calibration_metrics(q_det, y_det, config.calibration_bins);
  result.planner_like = calibration_metrics(q_noisy, y_noisy, config.calibration_bins);
  result.success_rate = result.deterministic.success_rate;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace stap::nn
