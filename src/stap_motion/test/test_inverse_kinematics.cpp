#include "stap_motion/inverse_kinematics.hpp"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "stap_core/geometry.hpp"

namespace stap::motion {
namespace {

JointVector random_joints(const PandaModel& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  JointVector q;
  for (int i = 0; i < 7; ++i) {
    q[i] = model.limits().lower[i] + unit(rng) * (model.limits().upper[i] - model.limits().lower[i]);
  }
  return q;
}

struct PoseError {
  double position;
  double orientation;
};

PoseError pose_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return {(a.translation() - b.translation()).norm(),
          stap::rotation_angle_between(Eigen::Quaterniond(a.linear()), Eigen::Quaterniond(b.linear()))};
}

Eigen::Isometry3d top_down(const Eigen::Vector3d& position, double yaw) {
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = position;
  target.linear() = stap::top_down_quaternion(yaw).toRotationMatrix();
  return target;
}

TEST(InverseKinematics, StatusNames) {
  EXPECT_STREQ(to_string(IkStatus::kSuccess), "success");
  EXPECT_STREQ(to_string(IkStatus::kUnreachable), "unreachable");
  EXPECT_STREQ(to_string(IkStatus::kJointLimits), "joint_limits");
  EXPECT_STREQ(to_string(IkStatus::kNoConvergence), "no_convergence");
}

TEST(InverseKinematics, HomePoseFromHomeIsImmediate) {
  const PandaModel model;
  const IkResult result = solve_ik(model, model.end_effector_pose(PandaModel::home()), PandaModel::home());
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_EQ(result.iterations, 0);
  EXPECT_TRUE(result.message.empty());
}

TEST(InverseKinematics, RoundTripOverRandomReachablePoses) {
  // FK of random in-limit configurations, solved from the home seed. Requirement: pose error < 1 mm and
  // < 0.01 rad for at least 99 % of the targets.
  const PandaModel model;
  std::mt19937_64 rng(2024);
  constexpr int kTrials = 1000;
  int successes = 0;
  int reported_ok = 0;
  long total_iterations = 0;
  for (int n = 0; n < kTrials; ++n) {
    const Eigen::Isometry3d target = model.end_effector_pose(random_joints(model, rng));
    const IkResult result = solve_ik(model, target, PandaModel::home());
    ASSERT_TRUE(model.within_limits(result.joints)) << "IK returned joints outside the limits";
    const PoseError error = pose_error(model.end_effector_pose(result.joints), target);
    // The reported errors describe the returned joints.
    EXPECT_NEAR(error.position, result.position_error, 1e-9);
    EXPECT_NEAR(error.orientation, result.orientation_error, 1e-6);
    if (error.position < 1e-3 && error.orientation < 0.01) ++successes;
    if (result.ok()) {
      ++reported_ok;
      EXPECT_LE(result.position_error, IkOptions{}.position_tolerance);
      EXPECT_LE(result.orientation_error, IkOptions{}.orientation_tolerance);
    } else {
      EXPECT_FALSE(result.message.empty());
    }
    total_iterations += result.iterations;
  }
  const double rate = static_cast<double>(successes) / kTrials;
  std::printf("IK round trip: %d / %d within 1 mm / 0.01 rad (%.1f %%), %d reported success, %.1f iterations "
              "on average\n",
              successes, kTrials, 100.0 * rate, reported_ok, static_cast<double>(total_iterations) / kTrials);
  RecordProperty("round_trip_success_rate", std::to_string(rate));
  EXPECT_GE(rate, 0.99);
}

TEST(InverseKinematics, TopDownWorkspaceTargetsAllSolve) {
  // The primitives' queries: gripper pointing down over the reference workspace (x ≥ 0.40, r < 0.70), from
  // 2 cm to 0.4 m above the table. Top-down, the gripper yaw is about joint 1 − joint 7, and joint 1 faces
  // the target, so a yaw is reachable when the wrist angle wrap(heading − yaw) is inside joint 7's ±2.8973.
  // (The reference URDF gives joint 7 ±20.9 rad, so its arm never meets this limit.) Yaws within ±2.8 of
  // the heading must all solve; since the pads are symmetric, callers turn other yaws by π.
  const PandaModel model;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> x(0.40, 0.70), y(-0.45, 0.45), z(0.02, 0.4), wrist(-2.8, 2.8);
  int tried = 0;
  while (tried < 300) {
    const Eigen::Vector3d p(x(rng), y(rng), z(rng));
    if (p.head<2>().norm() >= 0.70) continue;
    ++tried;
    const double target_yaw = stap::wrap_angle(std::atan2(p.y(), p.x()) - wrist(rng));
    const IkResult result = solve_ik(model, top_down(p, target_yaw), PandaModel::home());
    EXPECT_TRUE(result.ok()) << p.transpose() << " yaw " << target_yaw << ": " << result.message;
  }
}

TEST(InverseKinematics, TopDownYawOrItsFlipAlwaysSolves) {
  const PandaModel model;
  std::mt19937_64 rng(98);
  std::uniform_real_distribution<double> x(0.40, 0.70), y(-0.45, 0.45), z(0.02, 0.4), yaw(-M_PI, M_PI);
  int tried = 0;
  while (tried < 300) {
    const Eigen::Vector3d p(x(rng), y(rng), z(rng));
    if (p.head<2>().norm() >= 0.70) continue;
    ++tried;
    const double requested = yaw(rng);
    const IkResult direct = solve_ik(model, top_down(p, requested), PandaModel::home());
    const IkResult flipped = solve_ik(model, top_down(p, requested + M_PI), PandaModel::home());
    EXPECT_TRUE(direct.ok() || flipped.ok()) << p.transpose() << " yaw " << requested;
  }
}

TEST(InverseKinematics, NearbySeedConvergesQuickly) {
  const PandaModel model;
  const JointVector seed = PandaModel::home();
  Eigen::Isometry3d target = model.end_effector_pose(seed);
  target.translation() += Eigen::Vector3d(0.01, -0.01, 0.005);
  const IkResult result = solve_ik(model, target, seed);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_LT(result.iterations, 10);
  EXPECT_LT((result.joints - seed).cwiseAbs().maxCoeff(), 0.1);
}

TEST(InverseKinematics, FailsCleanlyOutOfReach) {
  const PandaModel model;
  const Eigen::Isometry3d target = top_down({1.5, 0.0, 0.3}, 0.0);
  const IkResult result = solve_ik(model, target, PandaModel::home());
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.status, IkStatus::kUnreachable);
  EXPECT_NE(result.message.find("from the shoulder"), std::string::npos) << result.message;
  EXPECT_GT(result.position_error, 0.5);
  EXPECT_TRUE(model.within_limits(result.joints));
}

TEST(InverseKinematics, ReportsHowFarWhenNotConverged) {
  // Just inside the reach sphere but with an orientation the stretched arm cannot take (pointing up from
  // below the table behind the base): no solution, and the message says how far the best attempt got.
  const PandaModel model;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() << -0.2, 0.0, -0.55;
  const IkResult result = solve_ik(model, target, PandaModel::home());
  EXPECT_FALSE(result.ok());
  EXPECT_TRUE(result.status == IkStatus::kNoConvergence || result.status == IkStatus::kJointLimits)
      << to_string(result.status);
  EXPECT_NE(result.message.find("position error"), std::string::npos) << result.message;
  EXPECT_TRUE(model.within_limits(result.joints));
}

TEST(InverseKinematics, DeterministicForASeed) {
  const PandaModel model;
  std::mt19937_64 rng(5);
  for (int n = 0; n < 20; ++n) {
    const Eigen::Isometry3d target = model.end_effector_pose(random_joints(model, rng));
    IkOptions options;
    options.seed = 42;
    const IkResult a = solve_ik(model, target, PandaModel::home(), options);
    const IkResult b = solve_ik(model, target, PandaModel::home(), options);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ((a.joints - b.joints).norm(), 0.0);
  }
}

TEST(InverseKinematics, NullSpaceKeepsJointOneFacingTheTarget) {
  // Redundancy resolution: for a top-down target off the x axis, the solution turns joint 1 towards it
  // (the reference's null-space target atan2(y, x)) rather than twisting the elbow sideways.
  const PandaModel model;
  const Eigen::Vector3d p(0.45, 0.25, 0.2);
  const IkResult result = solve_ik(model, top_down(p, 0.3), PandaModel::home());
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_NEAR(result.joints[0], std::atan2(p.y(), p.x()), 0.35);
}

}  // namespace
}  // namespace stap::motion
