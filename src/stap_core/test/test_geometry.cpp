#include "stap_core/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace stap {
namespace {

// Largest |coefficient|, by a plain loop: GCC 12 with -march=native (AVX-512) reports false
// "may be used uninitialised" warnings inside Eigen's vectorised reductions of fixed-size matrices.
template <typename Derived>
double max_abs(const Eigen::MatrixBase<Derived>& m) {
  double largest = 0.0;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) largest = std::max(largest, std::abs(static_cast<double>(m(r, c))));
  }
  return largest;
}

Eigen::Quaterniond random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized();
}

TEST(Geometry, PoseIsometryRoundTrip) {
  std::mt19937_64 rng(1);
  for (int n = 0; n < 100; ++n) {
    Pose pose;
    pose.position = Eigen::Vector3d::Random();
    pose.orientation = random_rotation(rng);
    const Pose back = Pose::from_isometry(pose.isometry());
    EXPECT_TRUE(approx_equal(pose, back, 1e-12, 1e-9));
    EXPECT_LT(max_abs(pose.isometry().matrix() - back.isometry().matrix()), 1e-12);
  }
}

TEST(Geometry, DefaultPoseIsIdentity) {
  const Pose pose;
  EXPECT_TRUE(pose.isometry().matrix().isIdentity(0.0));
}

TEST(Geometry, AxisAngleRoundTripAndRange) {
  std::mt19937_64 rng(2);
  for (int n = 0; n < 1000; ++n) {
    const Eigen::Quaterniond q = random_rotation(rng);
    const Eigen::Vector3d v = axis_angle_from_quaternion(q);
    EXPECT_LE(v.norm(), M_PI + 1e-12);
    EXPECT_LT(rotation_angle_between(q, quaternion_from_axis_angle(v)), 1e-9);
    // q and −q are the same rotation and give the same vector.
    Eigen::Quaterniond negated = q;
    negated.coeffs() = -q.coeffs();
    EXPECT_LT((axis_angle_from_quaternion(negated) - v).norm(), 1e-12);
  }
}

TEST(Geometry, AxisAngleOfKnownRotations) {
  EXPECT_TRUE(axis_angle_from_quaternion(Eigen::Quaterniond::Identity()).isZero(0.0));
  const Eigen::Quaterniond about_z(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  EXPECT_LT((axis_angle_from_quaternion(about_z) - Eigen::Vector3d(0, 0, 0.7)).norm(), 1e-12);
  // An angle above π comes back as the equivalent rotation the other way round.
  const Eigen::Quaterniond big(Eigen::AngleAxisd(4.0, Eigen::Vector3d::UnitX()));
  EXPECT_LT((axis_angle_from_quaternion(big) - Eigen::Vector3d(4.0 - 2 * M_PI, 0, 0)).norm(), 1e-12);
  // Tiny rotations stay accurate (series branch) and continuous with the general branch.
  const Eigen::Vector3d tiny(1e-10, -2e-10, 3e-10);
  EXPECT_LT((axis_angle_from_quaternion(quaternion_from_axis_angle(tiny)) - tiny).norm(), 1e-20);
  const Eigen::Vector3d small(1e-7, 0, 0);
  EXPECT_LT((axis_angle_from_quaternion(quaternion_from_axis_angle(small)) - small).norm(), 1e-18);
  // A non-normalised quaternion is normalised first.
  Eigen::Quaterniond scaled = about_z;
  scaled.coeffs() *= 3.0;
  EXPECT_LT((axis_angle_from_quaternion(scaled) - Eigen::Vector3d(0, 0, 0.7)).norm(), 1e-12);
}

TEST(Geometry, YawHelpers) {
  for (double yaw : {-3.0, -1.0, 0.0, 0.5, 2.0, 3.1}) {
    EXPECT_NEAR(yaw_of(yaw_quaternion(yaw)), yaw, 1e-12);
    EXPECT_NEAR(yaw_of(top_down_quaternion(yaw)), yaw, 1e-12);
    const Eigen::Matrix3d r = top_down_quaternion(yaw).toRotationMatrix();
    EXPECT_LT((r.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
    EXPECT_LT((r.col(0) - Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0)).norm(), 1e-12);
  }
  EXPECT_NEAR(yaw_of(yaw_quaternion(4.0)), 4.0 - 2 * M_PI, 1e-12);
  // Pointing the x axis straight up leaves the heading undefined: 0.
  EXPECT_EQ(yaw_of(Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()))), 0.0);
}

TEST(Geometry, RotationAngleBetween) {
  const Eigen::Quaterniond a = yaw_quaternion(0.2);
  const Eigen::Quaterniond b = yaw_quaternion(0.5);
  EXPECT_NEAR(rotation_angle_between(a, b), 0.3, 1e-12);
  EXPECT_NEAR(rotation_angle_between(b, a), 0.3, 1e-12);
  Eigen::Quaterniond negated = b;
  negated.coeffs() = -b.coeffs();
  EXPECT_NEAR(rotation_angle_between(a, negated), 0.3, 1e-12);
  EXPECT_NEAR(rotation_angle_between(yaw_quaternion(0.0), yaw_quaternion(M_PI)), M_PI, 1e-12);
  EXPECT_NEAR(rotation_angle_between(a, a), 0.0, 1e-15);
}

TEST(Geometry, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(-M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrap_angle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrap_angle(0.25), 0.25);
}

TEST(Geometry, ApproxEqualPose) {
  Pose a;
  Pose b;
  b.position.x() = 1e-4;
  EXPECT_FALSE(approx_equal(a, b, 1e-5, 1e-5));
  EXPECT_TRUE(approx_equal(a, b, 1e-3, 1e-5));
  b.position.x() = 0.0;
  b.orientation = yaw_quaternion(1e-3);
  EXPECT_FALSE(approx_equal(a, b, 1e-5, 1e-4));
  EXPECT_TRUE(approx_equal(a, b, 1e-5, 1e-2));
}

}  // namespace
}  // namespace stap
