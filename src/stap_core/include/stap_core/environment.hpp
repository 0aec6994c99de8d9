#pragma once

/// @file
/// The environment a single-step skill trains against (DESIGN §5). stap_nn's SAC trainer sees only this
/// interface; the simulator implements it (stap_apps joins the two), and tests implement toy versions.
///
/// An episode is one primitive execution: reset(seed) samples a scene from the skill's training
/// distribution and returns its observation, step(action) executes the primitive and returns the binary
/// reward. Everything random in an episode (the scene, the shuffle of the other objects, the heuristic
/// sampler) derives from the seed, so a seed replays the same episode: training runs resume exactly and
/// evaluation sets are fixed.

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "stap_core/normalization.hpp"
#include "stap_core/object_state.hpp"
#include "stap_core/policy_state.hpp"

namespace stap {

/// Length of a primitive's normalised action (every primitive takes 4 numbers in [−1, 1]).
constexpr int kActionDimension = 4;
/// A normalised action as the networks produce it.
using ActionVector = Eigen::Matrix<float, 1, kActionDimension>;

/// Identifier of the state layout of policy_state.hpp (rows of 12 features: end effector, the skill's
/// arguments in order, the other objects (shuffled in the policy state), empty rows; normalised by a
/// NormalizationTable; flattened row by row). Model files record it; change it whenever the layout changes.
inline constexpr const char* kStateLayoutId = "stap.state.v1:8x12:ee,arguments,others,empty:row-major";

/// What reset() returns.
struct SkillObservation {
  /// Γ(s): what the policy and the critics see (the other objects shuffled or not, as the environment is
  /// configured).
  StateVector policy_state = StateVector::Zero();
  /// The same rows in dynamics order (never shuffled). Rows 1..num_argument_rows are the skill's arguments
  /// in both orders; rows num_argument_rows + 1 .. num_object_rows are the other objects.
  StateVector dynamics_state = StateVector::Zero();
  /// Real object rows after the end-effector row (the table included), 0..kMaxObjects − 1.
  int num_object_rows = 0;
  /// The skill's object arguments, 0..num_object_rows.
  int num_argument_rows = 0;
};

/// What step() returns.
struct SkillStepResult {
  /// 1 if the primitive succeeded, else 0.
  float reward = 0.0f;
  /// The state after the primitive, in the dynamics order of the episode's observation (what a dynamics
  /// model learns to predict).
  StateVector next_dynamics_state = StateVector::Zero();
  /// Why it failed, for logs ("" on success).
  std::string failure;
};

/// Identifies what an environment's states mean; model files record it and refuse to load elsewhere.
struct SkillEnvironmentInfo {
  std::string skill;                              ///< "pick", "place", "pull", "push" (or a test's own name)
  std::string state_layout = kStateLayoutId;      ///< see kStateLayoutId
  NormalizationTable normalization = NormalizationTable::head();
  std::string simulator_preset;                   ///< e.g. "head", "paper_era"; "" for non-simulated ones
};

class SkillEnvironment {
 public:
  virtual ~SkillEnvironment();

  virtual SkillEnvironmentInfo info() const = 0;

  /// Starts an episode from `seed` (see the file comment) and returns its observation.
  virtual SkillObservation reset(std::uint64_t seed) = 0;

  /// The training-time random action for the current episode (the reference's sampler: the heuristic
  /// action plus noise most of the time, uniform otherwise), in [−1, 1]⁴. Deterministic given the episode's
  /// seed and the number of earlier calls in the episode.
  /// @throws FailedPreconditionError without a current episode.
  virtual ActionVector sample_heuristic_action() = 0;

  /// Executes the primitive with `action` (each component in [−1, 1]) and ends the episode.
  /// @throws InvalidArgumentError for a non-finite or out-of-range action; FailedPreconditionError without a
  ///         current episode (a second step needs a new reset).
  virtual SkillStepResult step(const ActionVector& action) = 0;
};

}  // namespace stap
