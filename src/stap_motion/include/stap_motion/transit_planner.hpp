#pragma once

/// @file
/// Collision-free transit motion for the Panda: OMPL sampling-based planning in joint space, between two
/// configurations or to an end-effector pose through IK from several seeds, then simplification,
/// shortcutting and a time parameterisation within the joint velocity and acceleration limits.
///
/// A query, step by step:
///   1. Validate: start and goal finite (else stap::InvalidArgumentError), within the joint limits
///      (kStartOutOfLimits / kGoalOutOfLimits), not in collision (kStartInCollision / kGoalInCollision);
///      a pose goal is solved by IK from the start, home and `ik_attempts − 2` seeded random configurations,
///      keeping up to `max_goal_configurations` distinct collision-free solutions (kNoIk when none converges,
///      kGoalInCollision when every solution collides).
///   2. The straight joint-space segment to the nearest goal, when it is free (`try_straight_line`): no
///      sampling at all.
///   3. Otherwise the configured OMPL planner (RRTConnect by default; RRT, PRM, LBKPIECE1, BITstar) until the
///      termination condition (time budget, optional collision-check budget, cancellation): kTimeout or
///      kCancelled when it ends without an exact solution.
///   4. Simplification: OMPL's vertex reduction and random shortcutting, then a greedy pass that links each
///      waypoint to the farthest later one it sees.
///   5. Timing: rest-to-rest trapezoidal segments (trajectory.hpp) within the limits × the scale factors.
///
/// Motions are checked with CollisionChecker::max_displacement: every segment is checked at configurations
/// no more than `resolution` (default 5 mm) apart in the workspace, for any point of the arm and the carried
/// object. Determinism: with `deterministic` (the default) every random generator of the query is seeded from
/// `seed` (the state samplers, the planner's own generator, the simplifier), so RRTConnect and RRT return the
/// same path for the same query whenever they end on a solution rather than on the time budget; add a check
/// budget (TerminationCondition::max_checks) for a machine-independent cut-off. LBKPIECE1's discretisation
/// keeps a generator OMPL seeds per process, PRM grows its roadmap in a second thread and BITstar draws from
/// its own samplers, so those three are not reproducible.
///
/// Thread safety: a TransitPlanner is immutable and may be shared; each query needs its own CollisionChecker.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stap_core/config.hpp"
#include "stap_motion/collision_checker.hpp"
#include "stap_motion/panda_model.hpp"
#include "stap_motion/termination.hpp"
#include "stap_motion/trajectory.hpp"

namespace stap::motion {

/// The planners available by name (those of OMPL 1.5.2 that suit single-query joint-space transit).
inline const std::vector<std::string>& transit_planner_names() {
  static const std::vector<std::string> names{"RRTConnect", "RRT", "PRM", "LBKPIECE1", "BITstar"};
  return names;
}

/// Named parameters with their ranges (stap_core/config.hpp: YAML loading, validation, get/set services).
struct TransitPlannerConfig {
  /// OMPL planner: one of transit_planner_names().
  std::string planner = "RRTConnect";
  /// Time budget of plan() calls that take no termination condition [s].
  double time_limit = 1.0;
  /// Collision-check budget of those calls (0: none). Deterministic, unlike the time budget.
  std::int64_t max_checks = 0;
  /// Tree extension step of RRT, RRTConnect and LBKPIECE1 in joint space [rad] (0: OMPL's default, a fifth
  /// of the joint space's extent).
  double range = 1.0;
  /// RRT's probability of sampling the goal.
  double goal_bias = 0.05;
  /// Workspace spacing of the configurations checked along every motion [m].
  double resolution = 0.005;
  /// Try the straight joint-space segment before sampling.
  bool try_straight_line = true;
  /// Simplify and shortcut the planner's path.
  bool simplify = true;
  /// IK seeds for pose goals (start, home, then random) and the most distinct solutions kept as goals.
  int ik_attempts = 8;
  int max_goal_configurations = 4;
  /// IK success tolerances for pose goals [m], [rad].
  double ik_position_tolerance = 1e-4;
  double ik_orientation_tolerance = 1e-3;
  /// Seed every random generator of a query from `seed` (see the file comment).
  bool deterministic = true;
  std::uint64_t seed = 0;
  /// Fractions of the Panda's velocity and acceleration limits the trajectory may use.
  double velocity_scale = 1.0;
  double acceleration_scale = 1.0;

  /// @throws stap::InvalidArgumentError naming the first bad field.
  void validate() const;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Choices;
    using stap::config::Range;
    a.field("planner", planner, "OMPL planner",
            Choices{"RRTConnect", "RRT", "PRM", "LBKPIECE1", "BITstar"});
    a.field("time_limit", time_limit, "planning time budget [s]", Range{1e-3, 600.0});
    a.field("max_checks", max_checks, "collision-check budget (0: none)", Range{0.0, 1e12});
    a.field("range", range, "tree extension step [rad] (0: OMPL default)", Range{0.0, 10.0});
    a.field("goal_bias", goal_bias, "RRT goal bias", Range{0.0, 1.0});
    a.field("resolution", resolution, "workspace motion-check resolution [m]", Range{1e-4, 0.05});
    a.field("try_straight_line", try_straight_line, "try the straight joint-space segment first");
    a.field("simplify", simplify, "simplify and shortcut the path");
    a.field("ik_attempts", ik_attempts, "IK seeds for pose goals", Range{1, 1000});
    a.field("max_goal_configurations", max_goal_configurations, "distinct IK goals kept", Range{1, 100});
    a.field("ik_position_tolerance", ik_position_tolerance, "IK position tolerance [m]", Range{1e-7, 0.01});
    a.field("ik_orientation_tolerance", ik_orientation_tolerance, "IK orientation tolerance [rad]", Range{1e-7, 0.1});
    a.field("deterministic", deterministic, "seed every random generator from seed");
    a.field("seed", seed, "random seed");
    a.field("velocity_scale", velocity_scale, "fraction of the joint velocity limits", Range{0.01, 1.0});
    a.field("acceleration_scale", acceleration_scale, "fraction of the joint acceleration limits", Range{0.01, 1.0});
  }
};

/// How a query ended.
enum class TransitStatus {
  kSolved,             ///< a collision-free, timed path
  kStartOutOfLimits,   ///< the start is outside the joint limits
  kGoalOutOfLimits,    ///< the goal configuration is outside the joint limits
  kStartInCollision,   ///< the start collides (with margin) or self-collides
  kGoalInCollision,    ///< the goal (every IK solution of a pose goal) collides
  kNoIk,               ///< no IK solution of the goal pose within tolerance
  kTimeout,            ///< the budget ran out before a path was found
  kCancelled,          ///< the termination condition's cancel flag was raised
  kPlannerError,       ///< OMPL failed in another way (the message says how)
};

/// "solved", "start_out_of_limits", "goal_out_of_limits", "start_in_collision", "goal_in_collision",
/// "no_ik", "timeout", "cancelled", "planner_error".
const char* asString(TransitStatus status);
inline const char* to_string(TransitStatus status) { return asString(status); }

struct TransitResult {
  TransitStatus status = TransitStatus::kPlannerError;
  /// Empty when solved; otherwise what failed (the colliding pair, the IK error, the budget).
  std::string message;
  /// Waypoints from the start to the goal inclusive (after simplification); empty unless solved.
  std::vector<JointVector> path;
  /// The timed path; empty unless solved.
  JointTrajectory trajectory;
  /// The goal configuration reached (for pose goals, the IK solution the path ends at).
  JointVector goal = JointVector::Zero();
  /// The straight segment was free: no sampling was needed.
  bool straight_line = false;
  /// The planner that produced the path ("" for straight lines).
  std::string planner;
  /// Waypoints before simplification.
  int raw_waypoints = 0;
  /// Wall time [s]: IK, sampling, simplification, and all of it.
  double ik_time = 0.0;
  double planning_time = 0.0;
  double simplification_time = 0.0;
  double total_time = 0.0;
  /// Collision checks this query spent.
  std::int64_t collision_checks = 0;

  bool ok() const { return status == TransitStatus::kSolved; }
};

class TransitPlanner {
 public:
  /// @throws stap::InvalidArgumentError if `config.validate()` fails.
  explicit TransitPlanner(TransitPlannerConfig config = {});

  const TransitPlannerConfig& config() const { return config_; }

  /// A path from `start` to `goal` within the config's budget (time_limit, max_checks).
  /// @throws stap::InvalidArgumentError when start or goal is not finite.
  TransitResult plan(CollisionChecker& checker, const JointVector& start, const JointVector& goal) const;
  /// As above, ending when `termination` is reached.
  TransitResult plan(CollisionChecker& checker, const JointVector& start, const JointVector& goal,
                     const TerminationCondition& termination) const;

  /// A path from `start` to any of the collision-free IK solutions of `goal_pose` (end-effector operational
  /// point, world frame; PandaModel conventions).
  /// @throws stap::InvalidArgumentError when start or the pose is not finite or the rotation not orthonormal.
  TransitResult plan_to_pose(CollisionChecker& checker, const JointVector& start,
                             const Eigen::Isometry3d& goal_pose) const;
  TransitResult plan_to_pose(CollisionChecker& checker, const JointVector& start, const Eigen::Isometry3d& goal_pose,
                             const TerminationCondition& termination) const;

  /// The goal configurations plan_to_pose would use (step 1 of the file comment), nearest to `start` first.
  /// Empty when there are none; then `status` (if given) is kNoIk or kGoalInCollision and `message` says why.
  std::vector<JointVector> goal_configurations(CollisionChecker& checker, const JointVector& start,
                                               const Eigen::Isometry3d& goal_pose, TransitStatus* status = nullptr,
                                               std::string* message = nullptr) const;

  /// True when every configuration along the straight segment a → b, at the config's resolution, is within
  /// the limits and collision-free (`a` itself is not checked).
  bool segment_free(CollisionChecker& checker, const JointVector& a, const JointVector& b) const;

  /// The termination condition of the config's budget.
  TerminationCondition default_termination() const;

 private:
  TransitResult plan_to_goals(CollisionChecker& checker, const JointVector& start,
                              const std::vector<JointVector>& goals, const TerminationCondition& termination,
                              TransitResult result) const;

  TransitPlannerConfig config_;
};

}  // namespace stap::motion
