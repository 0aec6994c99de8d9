#pragma once

/// @file
/// The one seam for free-space (transit) motion between pre-poses. The simulator asks a FreeSpacePlanner
/// for a collision-free joint path and time-parameterises it itself. StraightLineJointPlanner tries the
/// straight joint-space line; TransitFreeSpacePlanner (transit_free_space_planner.hpp) plans around
/// obstacles with OMPL when that line is blocked.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stap_core/object_state.hpp"
#include "stap_motion/panda_model.hpp"

namespace stap::sim {

/// What a collision query checks against, for planners that build their own collision model
/// (stap::motion::CollisionChecker): the objects at their current poses (the held one included), and what the
/// hand holds.
struct FreeSpaceScene {
  std::vector<SceneObject> objects;
  /// Name of the held object ("" when the hand is empty) and its pose in the end-effector frame.
  std::string held_object;
  Eigen::Isometry3d held_in_end_effector = Eigen::Isometry3d::Identity();
  /// Gap between the pads [m].
  double gripper_opening = 0.085;
};

/// Answers "does the arm (with whatever it holds) collide at this configuration?" against the current
/// scene. Implemented by the simulator over its physics world; valid only during a plan() call.
class CollisionQuery {
 public:
  virtual ~CollisionQuery() = default;
  /// Name of an object the arm or the held object penetrates at `joints`, or std::nullopt when free.
  virtual std::optional<std::string> collides(const motion::JointVector& joints) = 0;
  /// Spacing in joint space [rad, max norm] at which a path must be checked.
  virtual double check_resolution(const motion::JointVector& from, const motion::JointVector& to) const = 0;
  /// The scene behind the query, for planners that model it themselves; std::nullopt when unknown.
  virtual std::optional<FreeSpaceScene> scene() const { return std::nullopt; }
};

/// A planned joint path: waypoints from start to goal inclusive (the simulator interpolates linearly
/// between consecutive waypoints), or the reason there is none.
struct FreeSpacePath {
  bool ok = false;
  std::vector<motion::JointVector> waypoints;
  /// Name of the blocking object when !ok because of a collision.
  std::string blocking_object;
  std::string message;
};

class FreeSpacePlanner {
 public:
  virtual ~FreeSpacePlanner() = default;
  /// A collision-free path from `start` to `goal`. `start` itself is not checked (the arm is already there).
  virtual FreeSpacePath plan(const motion::PandaModel& model, const motion::JointVector& start,
                             const motion::JointVector& goal, CollisionQuery& query) = 0;
};

/// The default: the straight joint-space segment, checked at the query's resolution.
class StraightLineJointPlanner final : public FreeSpacePlanner {
 public:
  FreeSpacePath plan(const motion::PandaModel& model, const motion::JointVector& start,
                     const motion::JointVector& goal, CollisionQuery& query) override;
};

}  // namespace stap::sim
