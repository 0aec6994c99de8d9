#include "stap_sim/simulator_task.hpp"

#include <cmath>
#include <string>

#include "stap_core/errors.hpp"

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
  PrimitiveCall call{step.skill, step.arguments, {}};
  for (int i = 0; i < kActionDimension; ++i) {
    if (!(std::abs(action[i]) <= 1.0f)) {  // also rejects NaN
      throw InvalidArgumentError(step.to_string() + ": action[" + std::to_string(i) + "] = " +
                                 std::to_string(action[i]) + " is not in [-1, 1]");
    }
    call.action[static_cast<std::size_t>(i)] = action[i];
  }
  PrimitiveResult result = simulator_.execute(call);
  TaskStepOutcome out;
  out.reward = result.reward;
  out.failure_reason = result.success() ? "" : to_string(result.failure);
  out.failure_message = result.message;
  out.state = std::move(result.state);
  return out;
}

}  // namespace stap::sim
