#pragma once

/// @file
/// Collision checking of the Panda (links, gripper body, pads and a carried object) against a tabletop scene,
/// with ODE's colliders on a kinematic copy: geoms without bodies, no world, no physics step.
///
/// Model. The arm is PandaModel::collision_geometry() (base box, link capsules, gripper palm and finger boxes)
/// plus the two pads at the gripper opening, plus the attached object's parts rigidly in the end-effector
/// frame. The scene is object_geometry() of every object except the attached one.
///
/// Checks (in_collision):
///   - arm and attached object against the scene, with every arm and attached geom grown by `margin` (so a
///     configuration is in collision when anything comes closer than `margin` to an obstacle). The fixed base
///     is not checked against the scene (it stands on the table);
///   - self-collision between arm parts (and between the attached object and the arm) without margin: a
///     pair counts when its grown geoms overlap by more than 2 × margin. Pairs of the same or adjacent
///     frames (base, link1 … link7, hand) never count, nor pairs that already touch at the home configuration
///     (the "default" collisions of a MoveIt SRDF), nor the attached object against the hand and pads.
/// Cost: FK, ~20 geom poses and two ODE space collisions: about 2 µs per check in a five-object scene, with or
/// without a carried hook (bench/bench_collision.cpp, one core of the 2-vCPU development VM).
///
/// Distances (signed_distance) use the primitives without margin: the smallest signed distance between the
/// arm (or the attached object) and any scene object, GJK when apart, ODE's depth when overlapping
/// (distance.hpp); within 1 µm of the analytic value for separated primitives; about 8 µs per query.
///
/// Motion checks. max_displacement(a, b) bounds how far any point of the arm or attached object moves along
/// the straight joint-space segment a → b: Σ_j |Δq_j| · R_j, where R_j bounds the distance from joint j's axis
/// to every part distal to it (constant link offsets plus part extents). Checking a segment at
/// ceil(max_displacement / resolution) + 1 evenly spaced configurations thus checks it at `resolution` or
/// finer in the workspace.
///
/// Not thread-safe: a checker moves its own geoms. Use one per thread.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stap_core/object_state.hpp"
#include "stap_motion/panda_model.hpp"
#include "stap_motion/scene_geometry.hpp"

namespace stap::motion {

struct CollisionCheckerOptions {
  /// Clearance [m] the arm and the attached object keep from the scene; 0 checks contact only.
  double margin = 0.01;
  /// Check arm–arm and attached–arm pairs too.
  bool self_collision = true;
  /// Gap between the pads [m] (WorldSnapshot::gripper_opening); clamped to the gripper's range.
  double gripper_opening = 0.085;
  /// Scene objects (by name) left out of the checks, e.g. an object the gripper is about to grasp.
  std::vector<std::string> ignored_objects;
};

/// The first colliding pair found by check().
struct CollisionReport {
  bool collision = false;
  /// The arm part ("link4_elbow", "left pad", "hook/handle" for the attached object) and what it hit
  /// (a scene object's name, or another arm part for self-collisions).
  std::string robot_part;
  std::string object;
  bool self_collision = false;
  /// Overlap depth of the (margin-grown) geoms [m].
  double depth = 0.0;
};

/// The nearest scene obstacle.
struct ClearanceReport {
  /// Signed distance [m] (negative: penetration); +infinity when the scene is empty.
  double distance = 0.0;
  std::string robot_part;
  std::string object;
  Eigen::Vector3d robot_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_point = Eigen::Vector3d::Zero();
};

class CollisionChecker {
 public:
  /// @throws stap::InvalidArgumentError for a scene object with a bad shape, a non-finite pose, a negative
  ///         margin or an ignored name that is not in the scene.
  CollisionChecker(const PandaModel& model, std::vector<SceneObject> scene, CollisionCheckerOptions options = {});
  ~CollisionChecker();
  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  const PandaModel& model() const;
  const CollisionCheckerOptions& options() const;
  const std::vector<SceneObject>& scene() const;

  /// Carries `object` rigidly with the gripper. An object of the scene with the same name leaves the scene
  /// while attached. @throws stap::InvalidArgumentError for a bad shape or non-finite transform.
  void attach(const AttachedObject& object);
  void detach();
  const std::optional<AttachedObject>& attached() const;

  /// @throws stap::InvalidArgumentError if `margin` is negative or not finite.
  void set_margin(double margin);

  /// True when `joints` collide (see the file comment). Joints outside the limits are not rejected here.
  bool in_collision(const JointVector& joints);
  /// As in_collision, naming the first colliding pair.
  CollisionReport check(const JointVector& joints);

  /// Signed distance to the nearest scene obstacle, without margin.
  ClearanceReport signed_distance(const JointVector& joints);

  /// Upper bound on the workspace displacement of any arm or attached point along the segment a → b [m].
  double max_displacement(const JointVector& a, const JointVector& b) const;
  /// R_j of the file comment, per joint [m].
  const JointVector& lever_arms() const;

  /// Configurations checked so far (in_collision and check).
  std::int64_t checks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stap::motion
