#pragma once

/// @file
/// The Robotiq 2F-85 on the Panda, as the reference models it (franka_panda_robotiq.urdf, reference §1.1).
///
/// Frames. The gripper base ("hand") frame is the link-7 frame moved 0.107 m along its z (the flange), with
/// no rotation. The end-effector (operational point) frame is the gripper base moved a further 0.144 m along
/// z, i.e. link 7 + 0.251 m: the height of the pad-joint origins. The pads close along the gripper's y axis;
/// the "left" pad sits at −y, the "right" pad at +y.
///
/// Pad travel q (per pad, metres, [−0.002, 0.042]) is each pad's inward displacement from its joint origin
/// at |y| = 0.046. The opening is the gap between the inner pad faces: 2 (0.046 − q) − 0.00635, so
/// 0.0857 at q = 0, 0.0897 at q = −0.002 and 0.0017 at q = 0.042.

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "stap_motion/link_geometry.hpp"

namespace stap::motion {

struct GripperGeometry {
  /// Gripper base (flange) from the link-7 frame along z.
  double base_offset = 0.107;
  /// Operational point from the link-7 frame along z (reference ee_offset).
  double end_effector_offset = 0.251;
  /// Pad-joint origins from the gripper base: y = ∓pad_joint_y, z = pad_joint_z.
  double pad_joint_y = 0.046;
  double pad_joint_z = 0.144;
  /// Pad collision box centre relative to its joint origin, along z (URDF collision origin).
  double pad_box_z = -0.01;
  /// Pad collision box: x (width) × y (thickness, the closing direction) × z (length along the fingers).
  Eigen::Vector3d pad_size{0.022, 0.00635, 0.0575};
  /// Per-pad travel limits (URDF prismatic joint).
  double pad_travel_min = -0.002;
  double pad_travel_max = 0.042;
  /// Palm and knuckle/outer-finger boxes in the gripper-base frame (LinkGeometry::link = 7). Hand-sized from
  /// the 2F-85's published outer dimensions (≈ 0.149 m wide open, palm ≈ 0.075 m across), not from its
  /// meshes, and fixed at the open position: the finger linkage swings inward when closing, which these
  /// boxes ignore (the space between the pads belongs to the grasped object).
  std::vector<LinkGeometry> body;

  /// The reference 2F-85 with the default body boxes.
  GripperGeometry();

  /// Inner-face gap for a pad travel q (not clamped).
  double opening_from_travel(double pad_travel) const;
  /// Pad travel for an opening (not clamped; see min_opening/max_opening).
  double travel_from_opening(double opening) const;
  /// Opening at pad_travel_min (the widest the pads go).
  double max_opening() const;
  /// Opening at pad_travel_max (fingers fully closed on nothing).
  double min_opening() const;

  /// Pad collision-box centre poses {left (−y), right (+y)} in the end-effector frame for an opening,
  /// clamped to [min_opening(), max_opening()]. The boxes are aligned with the end-effector axes.
  std::array<Eigen::Isometry3d, 2> pad_poses_in_end_effector(double opening) const;

  /// The gripper-base frame in the end-effector frame (a pure −0.144 m z translation).
  Eigen::Isometry3d base_in_end_effector() const;
};

}  // namespace stap::motion
