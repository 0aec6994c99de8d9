#include "stap_core/snapshot.hpp"

#include <cmath>

namespace stap {

Observation WorldSnapshot::observation() const { return make_observation(end_effector, objects); }

const SceneObject* WorldSnapshot::find_object(const std::string& name) const {
  for (const auto& object : objects) {
    if (object.name == name) return &object;
  }
  return nullptr;
}

namespace {

bool exact_pose_equal(const Pose& a, const Pose& b) {
  return a.position == b.position && a.orientation.coeffs() == b.orientation.coeffs();
}

}  // namespace

bool operator==(const WorldSnapshot& a, const WorldSnapshot& b) {
  return a.objects == b.objects && exact_pose_equal(a.end_effector, b.end_effector) && a.arm_joints == b.arm_joints &&
         a.gripper_opening == b.gripper_opening && a.held_object == b.held_object &&
         exact_pose_equal(a.grasp_transform, b.grasp_transform);
}

bool operator!=(const WorldSnapshot& a, const WorldSnapshot& b) { return !(a == b); }

bool approx_equal(const WorldSnapshot& a, const WorldSnapshot& b, double position_tolerance,
                  double angle_tolerance) {
  if (a.objects.size() != b.objects.size() || a.held_object != b.held_object) return false;
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const SceneObject& x = a.objects[i];
    const SceneObject& y = b.objects[i];
    if (x.name != y.name || x.kind != y.kind ||
        !approx_equal(x.state, y.state, position_tolerance, angle_tolerance)) {
      return false;
    }
  }
  for (std::size_t j = 0; j < a.arm_joints.size(); ++j) {
    if (std::abs(a.arm_joints[j] - b.arm_joints[j]) > angle_tolerance) return false;
  }
  return approx_equal(a.end_effector, b.end_effector, position_tolerance, angle_tolerance) &&
         std::abs(a.gripper_opening - b.gripper_opening) <= position_tolerance &&
         (!a.holding() || approx_equal(a.grasp_transform, b.grasp_transform, position_tolerance, angle_tolerance));
}

}  // namespace stap
