#include "stap_motion/gripper_geometry.hpp"

#include <algorithm>

#include "stap_motion/panda_model.hpp"

namespace stap::motion {

GripperGeometry::GripperGeometry() {
  // Palm: the base housing from the flange up to just past the knuckle joints (z 0.055–0.061).
  body.push_back(box_at(kHandFrame, {0.0, 0.0, 0.035}, {0.075, 0.100, 0.070}, "gripper_palm"));
  // Knuckles and outer fingers at the open position: the linkage reaches |y| ≈ 0.07 at z ≈ 0.1 (URDF joint
  // chain). Kept outside |y| = 0.052, past the pads' outer faces (0.0512 at the widest travel), so the grasp
  // gap between the pads stays free.
  body.push_back(box_at(kHandFrame, {0.0, -0.065, 0.0875}, {0.030, 0.026, 0.075}, "gripper_left_finger"));
  body.push_back(box_at(kHandFrame, {0.0, 0.065, 0.0875}, {0.030, 0.026, 0.075}, "gripper_right_finger"));
}

double GripperGeometry::opening_from_travel(double pad_travel) const {
  return 2.0 * (pad_joint_y - pad_travel) - pad_size.y();
}

double GripperGeometry::travel_from_opening(double opening) const {
  return pad_joint_y - 0.5 * (opening + pad_size.y());
}

double GripperGeometry::max_opening() const { return opening_from_travel(pad_travel_min); }

double GripperGeometry::min_opening() const { return opening_from_travel(pad_travel_max); }

std::array<Eigen::Isometry3d, 2> GripperGeometry::pad_poses_in_end_effector(double opening) const {
  const double clamped = std::clamp(opening, min_opening(), max_opening());
  const double centre_y = pad_joint_y - travel_from_opening(clamped);  // |y| of each pad's box centre
  // The end-effector frame sits at the pad-joint height, so only the box's own z offset remains.
  const double centre_z = pad_joint_z + pad_box_z - (end_effector_offset - base_offset);
  std::array<Eigen::Isometry3d, 2> poses{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  poses[0].translation() = Eigen::Vector3d(0.0, -centre_y, centre_z);
  poses[1].translation() = Eigen::Vector3d(0.0, centre_y, centre_z);
  return poses;
}

Eigen::Isometry3d GripperGeometry::base_in_end_effector() const {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.translation().z() = -(end_effector_offset - base_offset);
  return transform;
}

}  // namespace stap::motion
