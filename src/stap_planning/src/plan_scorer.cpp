#include "stap_planning/plan_scorer.hpp"

#include <algorithm>
#include <cmath>

#include "stap_core/errors.hpp"

namespace stap::planning {

PlanScorer::~PlanScorer() = default;

ModelScorer::ModelScorer(SkillModels& models, ObjectiveConfig objective, std::uint64_t shuffle_seed)
    : models_(models), objective_(std::move(objective)), shuffle_seed_(shuffle_seed) {}

void ModelScorer::score(const PlanningProblem& problem, Eigen::Index batch, const float* actions,
                        std::vector<double>& scores) {
  const bool uncertainty = objective_.needs_uncertainty();
  if (uncertainty && !models_.has_uncertainty(problem)) {
    throw InvalidArgumentError("the objective needs Q uncertainty, but the skill models have none for this "
                               "skeleton (load the library with an uncertainty model)");
  }
  models_.rollout(problem, batch, actions, {0, uncertainty, shuffle_seed_}, rollout_);
  score_rollout(objective_, rollout_, problem.horizon(), batch, scores, scratch_);
}

void ModelScorer::describe(const PlanningProblem& problem, PlanResult& result) {
  const bool uncertainty = models_.has_uncertainty(problem);
  models_.rollout(problem, 1, result.actions.data(), {1, uncertainty, shuffle_seed_}, rollout_);
  const int T = problem.horizon();
  result.predicted_success = std::exp(static_cast<double>(rollout_.log_success[0]));
  result.q_mean.assign(static_cast<std::size_t>(T), 0.0);
  result.q_std.assign(static_cast<std::size_t>(T), 0.0);
  for (int t = 0; t < T; ++t) {
    result.q_mean[static_cast<std::size_t>(t)] = rollout_.q_mean(t, 0);
    result.q_std[static_cast<std::size_t>(t)] = rollout_.q_std(t, 0);
  }
  result.predicted_states.clear();
  for (int t = 0; t <= T; ++t) {
    result.predicted_states.push_back(predicted_observation(problem, rollout_, t, models_.normalization()));
  }
}

namespace {

double log_reward(double reward) { return std::log(std::clamp(reward, 1e-6, 1.0)); }

ActionVector action_at(const float* actions, Eigen::Index batch, int t, Eigen::Index b) {
  return Eigen::Map<const ActionVector>(actions + (t * batch + b) * kActionDimension);
}

}  // namespace

void SimulationScorer::score(const PlanningProblem& problem, Eigen::Index batch, const float* actions,
                             std::vector<double>& scores) {
  scores.assign(static_cast<std::size_t>(batch), 0.0);
  for (Eigen::Index b = 0; b < batch; ++b) {
    simulator_.restore(problem.initial_snapshot);
    double s = 0.0;
    bool failed = false;
    for (int t = 0; t < problem.horizon(); ++t) {
      if (!failed) {
        failed = simulator_.execute(problem.steps[static_cast<std::size_t>(t)].call, action_at(actions, batch, t, b))
                     .reward < 0.5;
      }
      s += failed ? log_reward(0.0) : 0.0;
    }
    scores[static_cast<std::size_t>(b)] = s;
  }
  simulator_.restore(problem.initial_snapshot);
}

void SimulationScorer::describe(const PlanningProblem& problem, PlanResult& result) {
  simulator_.restore(problem.initial_snapshot);
  const int T = problem.horizon();
  result.q_mean.assign(static_cast<std::size_t>(T), 0.0);
  result.q_std.assign(static_cast<std::size_t>(T), 0.0);
  result.predicted_states = {problem.initial_observation};
  double success = 1.0;
  for (int t = 0; t < T && success > 0.5; ++t) {
    const TaskStepOutcome out = simulator_.execute(problem.steps[static_cast<std::size_t>(t)].call,
                                                   action_at(result.actions.data(), 1, t, 0));
    result.q_mean[static_cast<std::size_t>(t)] = out.reward;
    result.predicted_states.push_back(out.state.observation());
    success *= out.reward;
  }
  while (static_cast<int>(result.predicted_states.size()) < T + 1) {
    result.predicted_states.push_back(result.predicted_states.back());
  }
  result.predicted_success = success;
  simulator_.restore(problem.initial_snapshot);
}

nn::MatrixF policy_plan(SkillModels& models, const PlanningProblem& problem, std::uint64_t shuffle_seed) {
  nn::RolloutResult rollout;
  models.rollout(problem, 1, nullptr, {0, false, shuffle_seed}, rollout);
  return rollout.actions.topRows(problem.horizon());
}

}  // namespace stap::planning
