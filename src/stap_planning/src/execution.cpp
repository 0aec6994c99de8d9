#include "stap_planning/execution.hpp"

#include <algorithm>

#include "stap_planning/plan_scorer.hpp"

namespace stap::planning {

bool EpisodeResult::success() const {
  return skeleton_length > 0 && static_cast<int>(steps.size()) == skeleton_length &&
         std::all_of(steps.begin(), steps.end(), [](const ExecutedStep& s) { return s.reward > 0.5; });
}

double EpisodeResult::subgoal_completion() const {
  if (skeleton_length == 0) return 0.0;
  double sum = 0.0;
  for (const ExecutedStep& s : steps) sum += s.reward;
  return sum / skeleton_length;
}

double EpisodeResult::predicted_success() const {
  double p = 1.0;
  for (const ExecutedStep& s : steps) p *= s.predicted_q;
  return steps.empty() ? 0.0 : p;
}

namespace {

PlanningTermination termination_for(const ExecutionOptions& options, const std::atomic<bool>* cancel) {
  PlanningTermination termination;
  if (options.plan_time_limit_s > 0.0) termination.time_limit(options.plan_time_limit_s);
  if (options.plan_sample_budget > 0) termination.sample_budget(options.plan_sample_budget);
  termination.cancel_flag(cancel);
  return termination;
}

}  // namespace

EpisodeResult execute_skeleton(TaskSimulator& simulator, const SkillSignatures& signatures, Planner& planner,
                               const std::vector<SkeletonStep>& skeleton, const ExecutionOptions& options,
                               const std::atomic<bool>* cancel, const ProgressCallback& progress,
                               const StepCallback& on_step) {
  EpisodeResult episode;
  episode.skeleton_length = static_cast<int>(skeleton.size());
  const WorldSnapshot start = simulator.snapshot();
  PlanningProblem problem = make_planning_problem(start, skeleton, signatures);  // validates before anything moves
  episode.states.push_back(start);

  PlanResult plan;
  for (std::size_t t = 0; t < skeleton.size(); ++t) {
    const bool replan = t == 0 || options.closed_loop;
    if (replan) {
      if (t > 0) {
        const std::vector<SkeletonStep> rest(skeleton.begin() + static_cast<std::ptrdiff_t>(t), skeleton.end());
        problem = make_planning_problem(simulator.snapshot(), rest, signatures);
      }
      plan = planner.plan(problem, termination_for(options, cancel), options.seed + t, progress);
      if (t == 0) episode.first_plan = plan;
      if (!plan.has_plan()) {
        episode.cancelled = plan.status == PlanStatus::kCancelled;
        break;
      }
    }
    const int row = replan ? 0 : static_cast<int>(t);  // open loop: row t of the first plan
    ExecutedStep step;
    step.call = skeleton[t];
    step.action = plan.actions.row(row);
    step.predicted_q = plan.q_mean[static_cast<std::size_t>(row)];
    step.q_std = plan.q_std[static_cast<std::size_t>(row)];
    step.planning_time_s = replan ? plan.planning_time_s : 0.0;
    step.plan_status = plan.status;
    const TaskStepOutcome outcome = simulator.execute(step.call, step.action);
    step.reward = outcome.reward;
    step.failure_reason = outcome.failure_reason;
    step.failure_message = outcome.failure_message;
    episode.steps.push_back(step);
    episode.states.push_back(outcome.state);
    if (on_step) on_step(step);
    if (outcome.reward < 0.5) break;
    if (cancel != nullptr && cancel->load()) {
      episode.cancelled = true;
      break;
    }
  }
  return episode;
}

}  // namespace stap::planning
