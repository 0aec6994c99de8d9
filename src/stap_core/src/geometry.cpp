#include "stap_core/geometry.hpp"

#include <cmath>

namespace stap {

Eigen::Isometry3d Pose::isometry() const {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = orientation.normalized().toRotationMatrix();
  transform.translation() = position;
  return transform;
}

Pose Pose::from_isometry(const Eigen::Isometry3d& transform) {
  Pose pose;
  pose.position = transform.translation();
  pose.orientation = Eigen::Quaterniond(transform.linear()).normalized();
  return pose;
}

Eigen::Vector3d axis_angle_from_quaternion(const Eigen::Quaterniond& rotation) {
  Eigen::Quaterniond q = rotation.normalized();
  // q and −q are the same rotation; the one with w ≥ 0 has its angle in [0, π].
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double sin_half = q.vec().norm();
  if (sin_half < 1e-8) {
    // angle ≈ 2 sin_half, so the rotation vector ≈ 2 v (error O(|v|³)).
    return 2.0 * q.vec();
  }
  const double angle = 2.0 * std::atan2(sin_half, q.w());
  return q.vec() * (angle / sin_half);
}

Eigen::Quaterniond quaternion_from_axis_angle(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-8) {
    Eigen::Quaterniond q(1.0, 0.5 * rotation_vector.x(), 0.5 * rotation_vector.y(), 0.5 * rotation_vector.z());
    return q.normalized();
  }
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation_vector / angle));
}

Eigen::Quaterniond yaw_quaternion(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

double yaw_of(const Eigen::Quaterniond& rotation) {
  const Eigen::Matrix3d r = rotation.normalized().toRotationMatrix();
  if (std::hypot(r(0, 0), r(1, 0)) < 1e-12) return 0.0;
  return std::atan2(r(1, 0), r(0, 0));
}

Eigen::Quaterniond top_down_quaternion(double yaw) {
  return yaw_quaternion(yaw) * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
}

double rotation_angle_between(const Eigen::Quaterniond& q1, const Eigen::Quaterniond& q2) {
  const Eigen::Quaterniond relative = q1.normalized().conjugate() * q2.normalized();
  // atan2 form: accurate for small angles, where acos(|w|) loses half the digits.
  return 2.0 * std::atan2(relative.vec().norm(), std::abs(relative.w()));
}

double wrap_angle(double angle) {
  double wrapped = std::remainder(angle, 2.0 * M_PI);  // in [−π, π]
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

bool approx_equal(const Pose& a, const Pose& b, double position_tolerance, double angle_tolerance) {
  return (a.position - b.position).norm() <= position_tolerance &&
         rotation_angle_between(a.orientation, b.orientation) <= angle_tolerance;
}

}  // namespace stap
