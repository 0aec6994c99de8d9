#pragma once

/// @file
/// The abstract simulator that planning executes against (DESIGN §2: stap_planning sees a simulator only
/// through this interface, never ODE). The ODE cell implements it (stap::sim::SimulatorTask); a real cell or a
/// test's toy world can as well.

#include <string>
#include <vector>

#include "stap_core/environment.hpp"
#include "stap_core/snapshot.hpp"

namespace stap {

/// One step of a plan skeleton: a skill and its object arguments, e.g. pull(blue_box, hook).
struct SkeletonStep {
  std::string skill;
  std::vector<std::string> arguments;

  /// "pull(blue_box, hook)".
  std::string to_string() const {
    std::string out = skill + "(";
    for (std::size_t i = 0; i < arguments.size(); ++i) out += (i ? ", " : "") + arguments[i];
    return out + ")";
  }
  bool operator==(const SkeletonStep& o) const { return skill == o.skill && arguments == o.arguments; }
};

/// What executing one primitive did.
struct TaskStepOutcome {
  double reward = 0.0;          ///< 1 on success, 0 otherwise
  std::string failure_reason;   ///< a short machine-readable name ("" on success), e.g. "out_of_workspace"
  std::string failure_message;  ///< text naming the objects involved
  WorldSnapshot state;          ///< the world afterwards
};

class TaskSimulator {
 public:
  virtual ~TaskSimulator() = default;
  /// The current full world state.
  virtual WorldSnapshot snapshot() const = 0;
  /// Puts the world back into `snapshot` exactly (the oracle relies on it).
  virtual void restore(const WorldSnapshot& snapshot) = 0;
  /// Executes `step` with the normalised `action` (components in [−1, 1]).
  /// @throws InvalidArgumentError for an unknown skill, a wrong arity, unknown objects or a bad action.
  virtual TaskStepOutcome execute(const SkeletonStep& step, const ActionVector& action) = 0;
};

}  // namespace stap
