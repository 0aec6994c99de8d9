#pragma once

/// @file
/// The simulator facade: an ODE table world with a kinematically driven Panda + Robotiq 2F-85, executing
/// the Pick/Place/Pull/Push primitives of the reference (stap_reference.md §1–3).
///
/// State model. Between primitives the world is a WorldSnapshot (settled poses, arm joints, gripper,
/// grasp). Each execute() builds a fresh ODE world from that snapshot, reseeds ODE with the simulator's
/// seed, runs the primitive and reads the result back into a snapshot. Consequences:
///   - the outcome of execute() is a pure function of (snapshot, call, seed, config);
///   - restore(snapshot()) followed by execute() gives bit-identical results to just continuing;
///   - velocities are not part of the state: every primitive ends with a wait until the objects are at rest
///     (up to settle_timeout), as the reference does.
///
/// Threading. A Simulator is not thread-safe. ODE's random generator (used by QuickStep's constraint
/// reordering) is process-global, so concurrent simulators in different threads lose determinism; use one
/// process per worker when determinism matters.

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "stap_core/errors.hpp"
#include "stap_core/observation.hpp"
#include "stap_core/snapshot.hpp"
#include "stap_motion/panda_model.hpp"
#include "stap_sim/free_space_motion.hpp"
#include "stap_sim/primitive.hpp"
#include "stap_sim/simulation_config.hpp"

namespace stap::sim {

/// A primitive call that cannot be executed at all: unknown skill, wrong arity, bad action, argument of
/// the wrong kind. (Unknown object names raise stap::NotFoundError, also an std::invalid_argument.)
class InvalidPrimitiveCallError : public InvalidArgumentError {
 public:
  using InvalidArgumentError::InvalidArgumentError;
};

/// A scene that cannot be simulated: duplicate names, more than 7 objects, no table, NaN poses, bad sizes.
class InvalidSceneError : public InvalidArgumentError {
 public:
  using InvalidArgumentError::InvalidArgumentError;
};

class Simulator {
 public:
  /// @throws stap::InvalidArgumentError if `config.validate()` fails.
  explicit Simulator(SimulationConfig config = {});
  ~Simulator();
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  const SimulationConfig& config() const;
  const motion::PandaModel& model() const;

  /// New episode: the objects (scene order, the table included, at most 7) with the arm at home, gripper
  /// open, nothing held; then lets the scene settle for up to `reset_settle_timeout`.
  /// `seed` fixes ODE's generator for this and every following execute().
  /// @throws InvalidSceneError (see the class).
  void reset(const std::vector<SceneObject>& objects, std::uint64_t seed = 0);

  /// The current world state.
  WorldSnapshot snapshot() const;

  /// Makes `snapshot` the current state exactly (no settling). Keeps the seed.
  /// @throws InvalidSceneError for an invalid scene, NotFoundError if the held object is not in it.
  void restore(const WorldSnapshot& snapshot);

  /// Restores from an observation alone (as perception gives it): object rows 1..n in the order, names and
  /// kinds of `layout` (whose own states are ignored), the arm at home, the gripper open, nothing held.
  /// Row 0 (the end effector) is ignored.
  /// @throws InvalidSceneError if the observation's row count differs from layout.size() or has NaNs.
  void restore(const Observation& observation, const std::vector<SceneObject>& layout);
  /// As above with the current scene's names and kinds as the layout.
  void restore(const Observation& observation);

  /// Lets the current scene settle (robot still) for up to `timeout` seconds.
  void settle(double timeout);

  /// Executes one primitive. Geometric and physical failures come back in the result (reward 0, reason);
  /// malformed calls throw.
  /// @throws InvalidPrimitiveCallError unknown skill, wrong argument count, repeated argument, action not
  ///         finite or outside [−1, 1], argument of the wrong kind (e.g. Pull's hook not a hook, Pick(table)).
  /// @throws stap::NotFoundError an argument names no object of the scene.
  /// @throws stap::FailedPreconditionError before the first reset().
  PrimitiveResult execute(const PrimitiveCall& call);

  std::uint64_t seed() const;
  void set_seed(std::uint64_t seed);

  /// Replaces the free-space planner (default: per SimulationConfig::free_space_planner, a
  /// TransitFreeSpacePlanner or a StraightLineJointPlanner). Precondition: non-null.
  void set_free_space_planner(std::shared_ptr<FreeSpacePlanner> planner);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stap::sim
