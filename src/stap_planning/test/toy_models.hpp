#pragma once

// The paper's Fig. 2 toy as SkillModels: "place" puts a block at x = a₀[0] with Q₀ = exp(−x²/(2·0.5²)) (any
// place works, the middle best); "push" then succeeds with Q₁ = exp(−(x − 0.6)²/(2·0.1²))·exp(−(a₁[0] + x)²/(2·0.2²))
// (the block must be near 0.6 and the push must mirror it). The product peaks at x* = 60/104 ≈ 0.577,
// a₁[0] = −x*, with p* ≈ 0.50; the greedy policy (x = 0, then a₁[0] = −x) reaches only ≈ 1.5e-8.
// Q std grows past x = 0.5 (std = 2·max(0, x − 0.5)), so uncertainty-aware objectives stop short of x*.

#include <algorithm>
#include <cmath>

#include "stap_core/errors.hpp"
#include "stap_planning/skill_models.hpp"

namespace stap::planning::test {

inline constexpr double kToyOptimum = 60.0 / 104.0;

class ToyModels : public SkillModels {
 public:
  explicit ToyModels(Eigen::Index max_batch = 4096) : max_batch_(max_batch) {}

  const nn::SkillSignature& signature(const std::string& skill) const override { return signatures_.signature(skill); }
  bool has_uncertainty(const PlanningProblem&) const override { return true; }
  std::string uncertainty_model(const PlanningProblem&) const override { return uncertainty_; }
  std::string uncertainty_ = "ensemble";  ///< what the toy's q_std claims to be
  Eigen::Index max_batch() const override { return max_batch_; }
  const NormalizationTable& normalization() const override { return table_; }

  void rollout(const PlanningProblem& problem, Eigen::Index batch, const float* actions, const RolloutQuery& query,
               nn::RolloutResult& r) override {
    if (batch < 1 || batch > max_batch_) throw InvalidArgumentError("batch out of range");
    ++calls;
    samples += batch;
    const int T = problem.horizon();
    r.log_success.setZero(batch);
    r.q_mean.setZero(T, batch);
    r.q_std.setZero(T, batch);
    r.actions.setZero(T * batch, kActionDimension);
    std::vector<double> x(static_cast<std::size_t>(batch), 0.0);
    for (int t = 0; t < T; ++t) {
      for (Eigen::Index b = 0; b < batch; ++b) {
        const double xb = x[static_cast<std::size_t>(b)];
        float a0 = 0.0f;
        if (actions != nullptr) {
          a0 = actions[(t * batch + b) * kActionDimension];
        } else {
          a0 = problem.steps[static_cast<std::size_t>(t)].call.skill == "place" ? 0.0f : static_cast<float>(-xb);
        }
        r.actions.row(t * batch + b).setZero();
        r.actions(t * batch + b, 0) = a0;
        double q = 0.0, std = 0.0;
        if (problem.steps[static_cast<std::size_t>(t)].call.skill == "place") {
          q = std::exp(-a0 * a0 / (2 * 0.25));
          x[static_cast<std::size_t>(b)] = a0;
          std = 2.0 * std::max(0.0, static_cast<double>(a0) - 0.5);
        } else {
          q = std::exp(-(xb - 0.6) * (xb - 0.6) / (2 * 0.01)) * std::exp(-(a0 + xb) * (a0 + xb) / (2 * 0.04));
        }
        r.q_mean(t, b) = static_cast<float>(q);
        r.q_std(t, b) = static_cast<float>(std);
        r.log_success[b] += static_cast<float>(std::log(std::clamp(q, 1e-6, 1.0)));
      }
    }
    r.best.clear();
    std::vector<int> order(static_cast<std::size_t>(batch));
    for (int b = 0; b < batch; ++b) order[static_cast<std::size_t>(b)] = b;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return r.log_success[a] > r.log_success[b]; });
    r.best.assign(order.begin(), order.begin() + query.top_k);
    r.best_states.setZero(query.top_k * (T + 1), kStateDimension);
  }

  long long calls = 0;
  long long samples = 0;

 private:
  Eigen::Index max_batch_;
  TableSkillSignatures signatures_;
  NormalizationTable table_ = NormalizationTable::head();
};

/// place(box, table) then push(box, hook): the toy's two steps (no scene is needed by the toy).
inline PlanningProblem toy_problem() {
  PlanningProblem p;
  p.steps.push_back({{"place", {"box", "table"}}, {1, 2}});
  p.steps.push_back({{"push", {"box", "hook"}}, {1, 3}});
  return p;
}

}  // namespace stap::planning::test
