#pragma once

/// @file
/// Rigid-body pose type and the rotation conversions the state vector needs (reference §2: orientations
/// enter the observation as axis-angle rotation vectors).

#include <Eigen/Geometry>

namespace stap {

/// A rigid pose: position in metres and a unit quaternion, both in the parent (usually world) frame.
/// Plain data; the quaternion is expected to be normalised (the conversions below normalise defensively).
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  /// The same pose as a homogeneous transform (parent ← this frame).
  Eigen::Isometry3d isometry() const;

  /// Pose from a transform. Precondition: the linear part is a rotation (no scale or shear).
  static Pose from_isometry(const Eigen::Isometry3d& transform);
};

/// Rotation vector (axis × angle) of a rotation, with the angle in [0, π]. The quaternion need not be
/// normalised; q and −q give the same result. Near angle 0 a series form keeps it smooth (no division by ~0).
Eigen::Vector3d axis_angle_from_quaternion(const Eigen::Quaterniond& rotation);

/// Inverse of axis_angle_from_quaternion: a unit quaternion rotating by |v| about v/|v| (identity for v = 0).
Eigen::Quaterniond quaternion_from_axis_angle(const Eigen::Vector3d& rotation_vector);

/// Rotation about world z by `yaw` radians.
Eigen::Quaterniond yaw_quaternion(double yaw);

/// Yaw of a rotation: the heading of its rotated x axis in the world xy plane, atan2(R(1,0), R(0,0)),
/// in (−π, π]. For a pure z rotation this is its angle; for a top-down gripper orientation
/// (top_down_quaternion) it is the gripper yaw. Returns 0 when the x axis is vertical (heading undefined).
double yaw_of(const Eigen::Quaterniond& rotation);

/// The "gripper pointing down" orientation used throughout STAP, yawed by `yaw`: Rz(yaw) · Rx(π).
/// Its x axis is (cos yaw, sin yaw, 0), its z axis (0, 0, −1); yaw_of() returns `yaw` (wrapped).
Eigen::Quaterniond top_down_quaternion(double yaw);

/// Angle in [0, π] of the relative rotation q1⁻¹ q2 (sign-invariant: q and −q are the same rotation).
double rotation_angle_between(const Eigen::Quaterniond& q1, const Eigen::Quaterniond& q2);

/// Wraps an angle into (−π, π].
double wrap_angle(double angle);

/// True when positions differ by at most `position_tolerance` metres and orientations by at most
/// `angle_tolerance` radians.
bool approx_equal(const Pose& a, const Pose& b, double position_tolerance = 1e-9, double angle_tolerance = 1e-9);

}  // namespace stap
