#include "stap_sim/simulator_task.hpp"

#include <string>

#include "stap_sim/action_vector.hpp"

namespace stap::sim {

std::vector<SkeletonStep> skeleton_steps(const std::vector<SkeletonAction>& skeleton) {
  std::vector<SkeletonStep> steps;
  steps.reserve(skeleton.size());
  for (const SkeletonAction& a : skeleton) steps.push_back({to_string(a.skill), a.args});
  return steps;
}

WorldSnapshot SimulatorTask::snapshot() const { return simulator_.snapshot(); }

void SimulatorTask::restore(const WorldSnapshot& snapshot) { simulator_.restore(snapshot); }

TaskStepOutcome SimulatorTask::execute(const SkeletonStep& step, const ActionVector& action) {
  PrimitiveResult result =
      simulator_.execute(PrimitiveCall{step.skill, step.arguments, checked_action(action, step.to_string())});
  TaskStepOutcome out;
  out.reward = result.reward;
  out.failure_reason = result.success() ? "" : to_string(result.failure);
  out.failure_message = result.message;
  out.state = std::move(result.state);
  return out;
}

}  // namespace stap::sim
