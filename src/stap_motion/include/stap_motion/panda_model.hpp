#pragma once

/// @file
/// Kinematic model of the Franka Panda with the Robotiq 2F-85, as in the reference (reference §1.1).
///
/// Kinematics: the published Franka modified (Craig) DH parameters, T_i = Rx(α_i) Tx(a_i) Rz(q_i) Tz(d_i):
///   i:   1      2      3      4       5        6      7      flange
///   a:   0      0      0      0.0825 −0.0825   0      0.088  0
///   d:   0.333  0      0.316  0       0.384    0      0      0.107
///   α:   0     −π/2    π/2    π/2    −π/2      π/2    π/2    0
/// The base (link0) is at the world origin, so the table top is z = 0.
///
/// End effector: link 7 + 0.251 m along its z, with link 7's orientation. At home the gripper points straight
/// down with its x axis along world +x, i.e. orientation Rx(π) = stap::top_down_quaternion(0); generally the
/// gripper yaw is stap::yaw_of(orientation) and a top-down pose of yaw θ is Rz(θ) Rx(π). Its y axis is the
/// pads' closing direction.

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "stap_motion/gripper_geometry.hpp"
#include "stap_motion/link_geometry.hpp"

namespace stap::motion {

using JointVector = Eigen::Matrix<double, 7, 1>;

/// Per-joint limits: positions (rad), velocity (rad/s), acceleration (rad/s²).
struct JointLimits {
  JointVector lower;
  JointVector upper;
  JointVector max_velocity;
  JointVector max_acceleration;
};

/// Number of frames link_poses() returns: link1..link7 and the hand.
constexpr int kNumLinkFrames = 8;
/// Index of the hand (gripper base) in link_poses().
constexpr int kHandFrame = 7;

/// Stateless and cheap to copy; all methods are const and thread-safe.
class PandaModel {
 public:
  PandaModel();

  /// The reference home configuration [0, −0.5, 0, −2.28, 0, 1.78, 0] (= stap::kHomeArmJoints).
  static JointVector home();

  /// Franka's published limits (datasheet): positions, velocities, accelerations.
  const JointLimits& limits() const { return limits_; }

  /// True when every joint is within [lower − tolerance, upper + tolerance] and finite.
  bool within_limits(const JointVector& joints, double tolerance = 0.0) const;

  /// `joints` clamped into the position limits.
  JointVector clamp_to_limits(const JointVector& joints) const;

  /// Link-7 frame + 0.107 m along z (the flange, = the gripper base frame), world frame.
  Eigen::Isometry3d flange_pose(const JointVector& joints) const;

  /// Operational point (link 7 + 0.251 m), world frame; see the file comment for the orientation convention.
  Eigen::Isometry3d end_effector_pose(const JointVector& joints) const;

  /// World poses of link1..link7 (the DH frames i = 1..7) and, last, the hand (gripper base = flange).
  std::array<Eigen::Isometry3d, kNumLinkFrames> link_poses(const JointVector& joints) const;

  /// Geometric Jacobian of the end-effector point in the world frame: rows [linear velocity; angular
  /// velocity], columns joints 1..7.
  Eigen::Matrix<double, 6, 7> jacobian(const JointVector& joints) const;

  /// End-effector pose and Jacobian in one pass (what IK needs per iteration).
  void end_effector_pose_and_jacobian(const JointVector& joints, Eigen::Isometry3d* pose,
                                      Eigen::Matrix<double, 6, 7>* jacobian) const;

  /// Coarse, conservative collision primitives of the arm (links 1..7 as capsules, hand palm and fingers as
  /// boxes; link0 with link = LinkGeometry::kWorld). Each capsule is sized by hand from the kinematic layout
  /// and Franka's published link dimensions (housings ≈ 0.12–0.13 m across), inflated by about 1 cm; they are
  /// not fitted to the meshes. The finger pads are not included: they move, see gripper().
  const std::vector<LinkGeometry>& collision_geometry() const { return collision_geometry_; }

  /// The Robotiq 2F-85 dimensions and pad kinematics.
  const GripperGeometry& gripper() const { return gripper_; }

  /// Shoulder (joint-2 axis) position in the world frame: the centre of the reachable sphere.
  static Eigen::Vector3d shoulder_position();

  /// Upper bound on the distance from the shoulder to the end-effector point (arm fully stretched), metres.
  static double max_reach();

 private:
  JointLimits limits_;
  std::vector<LinkGeometry> collision_geometry_;
  GripperGeometry gripper_;
};

}  // namespace stap::motion
