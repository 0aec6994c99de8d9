#pragma once

/// @file
/// Scene generation for a task by seeded rejection sampling, as the reference's TableEnv.reset does
/// (stap_reference.md §1.3 "Poses" and "Reset loop").
///
/// One attempt:
///   1. Draw a variant (sub-task) by its probability — again after every `attempts_per_variant` failed
///      attempts (the reference redraws after 100) — and, every attempt, the objects of the optional slots
///      and groups (config/tasks/README.md). Predicates naming an absent object are dropped.
///   2. Place the objects, parents before children, in the order of their on() predicates:
///        - yaw: aligned(o) → N(0, 0.05) clipped to ±0.1 rad about the zone's mean (rack: π/2 in the
///          workspace, 0 beyond), otherwise uniform in [−π, π];
///        - position on the table: uniform in the region of o's zone predicate, shrunk by o's rotated
///          half-extent (workspace x ∈ [0.40, 0.70]; beyond x ∈ [0.536, 0.9]; operational [0.50, 0.60];
///          obstruction [0.575, 0.70]; collision [0.40, 0.50]; ood [−0.3, 0.28]; otherwise the table from
///          x = 0.28; y within the table), intersected with the infront(o, rack) region; a hook's margin is
///          scaled by 0.25 in the operational, obstruction and collision zones; poslimit(rack) instead puts
///          the rack within ±0.01 of (0.44, −0.33) (workspace) or (0.82, 0) (beyond; either, uniformly, when
///          no zone is given);
///        - position on a rack or box: the heuristic stable region of the parent's top face (reference
///          On.compute_stable_region);
///        - height: 0.05 m above the parent's top; tippable(o) tips a box 90° about a random horizontal axis
///          with probability 0.1;
///        - up to `pose_attempts` (10) poses per object, each kept only if o's free() and zone predicates hold
///          against the objects placed so far and o does not interpenetrate any of them (the reference
///          leaves interpenetration to the physics; rejecting it here saves an attempt).
///   3. inhand(o): a grasp drawn as the reference's Inhand sampler does (box: across x or y near the
///      centre, between 2 cm above its bottom and its top; hook: the handle with probability 0.38/0.58 or
///      when handlegrasp/upperhandlegrasp asks, else the head), the object attached to the gripper.
///   4. The robot's start: the reference drives the arm to a random top-down pose (xy uniform in
///      x ∈ [0.28, 0.7], y ∈ [−0.45, 0.45] with r < 0.7, z = 0.4, yaw uniform); here the arm is put there
///      directly through inverse kinematics (Simulator::restore), falling back to home when no IK solution is
///      found in a few draws. `random_robot_start = false` keeps it at home.
///   5. Settle in the Simulator (≤ reset_settle_timeout, 1 s). Reject when the scene is still moving (it moves
///      more than `settle_tolerance` during a further `settle_check_time`), an object's centre is below the
///      table top, an object fell off its non-table parent (not above it), the held object was lost, or any
///      predicate of the initial state is false (stap_sim/predicates.hpp).
/// After `max_attempts` failed attempts generate() throws SceneGenerationError.
///
/// Determinism: the result is a pure function of (task, options, seed) for a given build of the standard
/// library (its distributions are implementation-defined): one std::mt19937_64 seeded with the seed drives
/// every draw, and the Simulator settles with the same seed. A SceneGenerator is not thread-safe, and ODE's
/// generator is process-global (simulator.hpp): for deterministic parallel generation use one process each.
///
/// Statistics: a rejected attempt counts once for every reason it failed (after settling several predicates
/// can be false at once), so the per-reason counts may sum to more than the rejections.

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_core/snapshot.hpp"
#include "stap_sim/predicates.hpp"
#include "stap_sim/simulation_config.hpp"
#include "stap_sim/simulator.hpp"
#include "stap_sim/task_spec.hpp"

namespace stap::sim {

struct SceneGeneratorOptions {
  /// Attempts per generate() call before giving up.
  int max_attempts = 500;
  /// Failed attempts after which a new variant is drawn (reference: 100 seeds per task sample).
  int attempts_per_variant = 100;
  /// Pose draws per object (reference On.MAX_SAMPLE_ATTEMPTS).
  int pose_attempts = 10;
  /// Height above the support at which objects are dropped [m] (reference: the aabb epsilon, 0.05).
  double drop_height = 0.05;
  /// Probability of tipping a tippable box (reference EPSILONS["tipping"]).
  double tipping_probability = 0.1;
  /// Drive the arm to a random start pose (reference) instead of home.
  bool random_robot_start = true;
  /// IK draws for the random start before falling back to home.
  int robot_start_attempts = 10;
  /// Settle the scene in the simulator and run the physical checks (off: geometric sampling only, with the
  /// objects put on their supports instead of dropped).
  bool settle = true;
  /// Rest check after settling: a further settle of this length [s] must move no object by more than
  /// `settle_tolerance` [m] (or 10 × that in radians).
  double settle_check_time = 0.1;
  double settle_tolerance = 0.002;
  /// Box sizes of the catalogue: "head" or "paper".
  std::string box_sizes = "head";
  /// Tolerances of the predicate checks (predicates.hpp).
  PredicateOptions predicates;

  /// Throws stap::InvalidArgumentError naming the first bad field.
  void validate() const;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Choices;
    using stap::config::Range;
    a.field("max_attempts", max_attempts, "attempts per scene before giving up", Range{1, 1000000});
    a.field("attempts_per_variant", attempts_per_variant, "failed attempts before a new variant is drawn",
            Range{1, 1000000});
    a.field("pose_attempts", pose_attempts, "pose draws per object", Range{1, 10000});
    a.field("drop_height", drop_height, "drop height above the support [m]", Range{0.0, 0.5});
    a.field("tipping_probability", tipping_probability, "probability of tipping a tippable box", Range{0.0, 1.0});
    a.field("random_robot_start", random_robot_start, "random top-down start pose instead of home");
    a.field("robot_start_attempts", robot_start_attempts, "IK draws for the random start", Range{1, 1000});
    a.field("settle", settle, "settle in the simulator and run the physical checks");
    a.field("settle_check_time", settle_check_time, "rest-check settle length [s]", Range{0.0, 10.0});
    a.field("settle_tolerance", settle_tolerance, "largest motion during the rest check [m]", Range{0.0, 1.0});
    a.field("box_sizes", box_sizes, "catalogue box sizes", Choices{"head", "paper"});
    a.field("predicates", predicates, "tolerances of the predicate checks");
  }
};

/// Why attempts were rejected: a count per reason. Keys are grounded predicates ("free(blue_box)") for
/// predicate failures (while sampling a pose or after settling) and these names otherwise:
/// "not_at_rest", "below_table", "fell_off(<child>, <parent>)", "dropped(<object>)",
/// "no_region(<predicate>)" (an empty sampling region), "overlap(<object>)" (no pose without
/// interpenetration).
using RejectionCounts = std::map<std::string, long>;

/// Bookkeeping of one or more generate() calls.
struct GenerationStats {
  long attempts = 0;
  long rejections = 0;
  RejectionCounts reasons;
  /// Wall-clock time spent [s].
  double seconds = 0.0;

  void merge(const GenerationStats& other);
  /// The counts summed per predicate name ("free", "nonblocking", "not_at_rest", "fell_off", ...).
  RejectionCounts by_predicate() const;
};

/// A generated scene.
struct GeneratedScene {
  std::string task;
  /// Index of the variant drawn (TaskSpec::variants).
  int variant = 0;
  /// The settled objects (scene order, table first as in the task file, absent slots left out).
  std::vector<SceneObject> objects;
  /// The full state to start from: objects, the arm at its start pose, the held object and its grasp.
  /// Simulator::restore(snapshot) reproduces it exactly.
  WorldSnapshot snapshot;
  /// The skeleton and the initial state with absent objects dropped.
  std::vector<SkeletonAction> skeleton;
  std::vector<Predicate> initial_state;
  /// Slot name → catalogue object it holds (e.g. "table_box_1" → "red_box"); present slots only.
  std::map<std::string, std::string> catalogue;
  /// The seed and the number of attempts it took (1 = the first attempt succeeded).
  std::uint64_t seed = 0;
  int attempts = 0;
  /// Rejections of this call.
  GenerationStats stats;
};

/// generate() ran out of attempts. The message names the task, the seed, the attempt count and the
/// predicates (or physical checks) that failed most often.
class SceneGenerationError : public std::runtime_error {
 public:
  SceneGenerationError(const std::string& message, GenerationStats stats)
      : std::runtime_error(message), stats_(std::move(stats)) {}
  const GenerationStats& stats() const { return stats_; }

 private:
  GenerationStats stats_;
};

class SceneGenerator {
 public:
  /// @throws stap::InvalidArgumentError if the options or the simulation config are invalid, or the task names
  ///         objects it does not declare (a TaskSpec from parse_task_spec is always valid).
  explicit SceneGenerator(TaskSpec task, SceneGeneratorOptions options = {}, SimulationConfig sim = {});
  ~SceneGenerator();
  SceneGenerator(SceneGenerator&&) noexcept;
  SceneGenerator& operator=(SceneGenerator&&) noexcept;

  const TaskSpec& task() const;
  const SceneGeneratorOptions& options() const;

  /// A scene satisfying the task's initial state, deterministic for `seed`.
  /// @throws SceneGenerationError after max_attempts failed attempts.
  GeneratedScene generate(std::uint64_t seed);

  /// The simulator used for settling (left holding the last generated scene's state).
  Simulator& simulator();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The evaluator context for a generated scene: its initial state, held object and grasp. The context points
/// at `scene.initial_state`: keep the scene alive while using it.
PredicateContext predicate_context(const GeneratedScene& scene, const PredicateOptions& options = {});

}  // namespace stap::sim
