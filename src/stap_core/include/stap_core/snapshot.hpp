#pragma once

/// @file
/// The full restorable world state. The observation is not the whole world (DESIGN §3): a snapshot adds the
/// arm's joints, the gripper opening, the held object and its grasp transform.

#include <array>
#include <string>
#include <vector>

#include "stap_core/geometry.hpp"
#include "stap_core/object_state.hpp"
#include "stap_core/observation.hpp"

namespace stap {

/// The Panda home configuration of the reference (franka_panda_sim.yaml q_home), radians. The one
/// definition; stap::motion::PandaModel::home() returns it too.
inline constexpr std::array<double, 7> kHomeArmJoints{0.0, -0.5, 0.0, -2.28, 0.0, 1.78, 0.0};

/// Gap between the inner faces of the Robotiq 2F-85 pads when fully open at pad travel 0 (2 × 0.046 − 0.00635,
/// reference §1.1 geometry), rounded to the gripper's nominal 85 mm stroke.
inline constexpr double kGripperOpenOpening = 0.085;

struct WorldSnapshot {
  /// Scene objects in scene order (the table included); the order fixes the observation rows.
  std::vector<SceneObject> objects;
  /// Operational point of the gripper (link 7 + 0.251 m), world frame.
  Pose end_effector;
  /// Arm joint angles, radians.
  std::array<double, 7> arm_joints = kHomeArmJoints;
  /// Distance in metres between the inner faces of the two finger pads (0.085 = open; about 0.0017 when
  /// closed on nothing). stap::motion::GripperGeometry converts it to pad travel.
  double gripper_opening = kGripperOpenOpening;
  /// Name of the grasped object; empty when nothing is held.
  std::string held_object;
  /// Pose of the held object in the end-effector frame (identity, and meaningless, when nothing is held).
  Pose grasp_transform;

  /// make_observation(end_effector, objects). @throws InvalidArgumentError if there are more than 7 objects.
  Observation observation() const;

  /// The object called `name`, or nullptr.
  const SceneObject* find_object(const std::string& name) const;

  bool holding() const { return !held_object.empty(); }
};

/// Exact equality of every field.
bool operator==(const WorldSnapshot& a, const WorldSnapshot& b);
bool operator!=(const WorldSnapshot& a, const WorldSnapshot& b);

/// Same objects (names, kinds, order) and held object; poses, shapes and opening within `position_tolerance`
/// metres; orientations and joints within `angle_tolerance` rad; the grasp transform likewise, compared only
/// while an object is held.
bool approx_equal(const WorldSnapshot& a, const WorldSnapshot& b, double position_tolerance = 1e-6,
                  double angle_tolerance = 1e-6);

}  // namespace stap
