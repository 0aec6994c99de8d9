#pragma once

/// @file
/// The ODE cell as the planners' stap::TaskSimulator: snapshot/restore and primitive execution of a
/// stap::sim::Simulator, which it borrows (the caller keeps it alive and does not use it concurrently).

#include <vector>

#include "stap_core/task_simulator.hpp"
#include "stap_sim/simulator.hpp"
#include "stap_sim/task_spec.hpp"

namespace stap::sim {

/// A task's skeleton (SkeletonAction, skills as enumerators) as the planners' SkeletonSteps (skill names).
std::vector<SkeletonStep> skeleton_steps(const std::vector<SkeletonAction>& skeleton);

class SimulatorTask : public stap::TaskSimulator {
 public:
  explicit SimulatorTask(Simulator& simulator) : simulator_(simulator) {}

  WorldSnapshot snapshot() const override;
  void restore(const WorldSnapshot& snapshot) override;
  /// @throws stap::InvalidArgumentError as Simulator::execute, and for a non-finite or out-of-range action.
  TaskStepOutcome execute(const SkeletonStep& step, const ActionVector& action) override;

 private:
  Simulator& simulator_;
};

}  // namespace stap::sim
