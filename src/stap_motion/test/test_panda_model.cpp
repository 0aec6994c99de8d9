#include "stap_motion/panda_model.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "stap_core/geometry.hpp"
#include "stap_core/snapshot.hpp"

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

// Independent forward kinematics: the URDF joint origins of franka_description (translation, then roll about
// x, then the joint rotation about z), composed with Eigen's generic transforms instead of the model's DH code.
std::array<Eigen::Isometry3d, 8> urdf_chain(const JointVector& q) {
  struct Origin {
    Eigen::Vector3d xyz;
    double roll;
  };
  const Origin origins[7] = {{{0, 0, 0.333}, 0.0},     {{0, 0, 0}, -M_PI / 2},     {{0, -0.316, 0}, M_PI / 2},
                             {{0.0825, 0, 0}, M_PI / 2}, {{-0.0825, 0.384, 0}, -M_PI / 2}, {{0, 0, 0}, M_PI / 2},
                             {{0.088, 0, 0}, M_PI / 2}};
  std::array<Eigen::Isometry3d, 8> frames;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    t = t * Eigen::Translation3d(origins[i].xyz) * Eigen::AngleAxisd(origins[i].roll, Eigen::Vector3d::UnitX()) *
        Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ());
    frames[i] = t;
  }
  frames[7] = t * Eigen::Translation3d(0, 0, 0.107);
  return frames;
}

void expect_isometry_near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tolerance) {
  EXPECT_LE((a.translation() - b.translation()).norm(), tolerance);
  EXPECT_LE((a.linear() - b.linear()).norm(), tolerance);
}

TEST(PandaModel, HomeIsTheReferenceConfiguration) {
  const JointVector home = PandaModel::home();
  const double expected[7] = {0, -0.5, 0, -2.28, 0, 1.78, 0};
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(home[i], expected[i]);
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(home[i], stap::kHomeArmJoints[i]);
  EXPECT_TRUE(PandaModel().within_limits(home));
}

TEST(PandaModel, ZeroConfigurationMatchesPublishedFlangePosition) {
  const PandaModel model;
  const Eigen::Isometry3d flange = model.flange_pose(JointVector::Zero());
  EXPECT_NEAR(flange.translation().x(), 0.088, 1e-12);
  EXPECT_NEAR(flange.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(flange.translation().z(), 0.333 + 0.316 + 0.384 - 0.107, 1e-12);
  const Eigen::Isometry3d ee = model.end_effector_pose(JointVector::Zero());
  EXPECT_NEAR(ee.translation().z(), 1.033 - 0.251, 1e-12);
}

TEST(PandaModel, HomeEndEffectorPointsDownInFrontOfTheBase) {
  const PandaModel model;
  const Eigen::Isometry3d ee = model.end_effector_pose(PandaModel::home());
  const Eigen::Vector3d p = ee.translation();
  EXPECT_GT(p.x(), 0.3);
  EXPECT_LT(p.x(), 0.55);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  // The reference home puts the pads at its 0.4 m lift height: (0.4017, 0, 0.3998).
  EXPECT_NEAR(p.z(), 0.4, 0.005);
  // q2 − q4 − q6 = 0 at home, so the gripper is exactly top-down with yaw 0: orientation Rx(π).
  EXPECT_LT((ee.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((ee.linear().col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT(stap::rotation_angle_between(Eigen::Quaterniond(ee.linear()), stap::top_down_quaternion(0.0)), 1e-9);
  EXPECT_NEAR(stap::yaw_of(Eigen::Quaterniond(ee.linear())), 0.0, 1e-12);
  RecordProperty("home_ee_x", std::to_string(p.x()));
  RecordProperty("home_ee_z", std::to_string(p.z()));
}

TEST(PandaModel, JointOneYawsTheGripper) {
  const PandaModel model;
  JointVector q = PandaModel::home();
  q[0] = 0.7;
  const Eigen::Isometry3d ee = model.end_effector_pose(q);
  EXPECT_NEAR(stap::yaw_of(Eigen::Quaterniond(ee.linear())), 0.7, 1e-12);
  EXPECT_NEAR(std::atan2(ee.translation().y(), ee.translation().x()), 0.7, 1e-12);
}

TEST(PandaModel, LinkPosesMatchAnIndependentUrdfComposition) {
  const PandaModel model;
  std::mt19937_64 rng(7);
  for (int n = 0; n < 200; ++n) {
    const JointVector q = n == 0 ? PandaModel::home() : random_joints(model, rng);
    const auto links = model.link_poses(q);
    const auto reference = urdf_chain(q);
    for (int i = 0; i < kNumLinkFrames; ++i) expect_isometry_near(links[i], reference[i], 1e-12);
    expect_isometry_near(model.flange_pose(q), reference[7], 1e-12);
    Eigen::Isometry3d ee = reference[6] * Eigen::Translation3d(0, 0, 0.251);
    expect_isometry_near(model.end_effector_pose(q), ee, 1e-12);
  }
}

TEST(PandaModel, JacobianMatchesFiniteDifferences) {
  const PandaModel model;
  std::mt19937_64 rng(11);
  constexpr double h = 1e-6;
  for (int n = 0; n < 50; ++n) {
    const JointVector q = random_joints(model, rng);
    const Eigen::Matrix<double, 6, 7> jacobian = model.jacobian(q);
    for (int j = 0; j < 7; ++j) {
      JointVector plus = q, minus = q;
      plus[j] += h;
      minus[j] -= h;
      const Eigen::Isometry3d a = model.end_effector_pose(plus);
      const Eigen::Isometry3d b = model.end_effector_pose(minus);
      const Eigen::Vector3d linear = (a.translation() - b.translation()) / (2 * h);
      const Eigen::Vector3d angular =
          stap::axis_angle_from_quaternion(Eigen::Quaterniond(a.linear() * b.linear().transpose())) / (2 * h);
      EXPECT_LT((jacobian.block<3, 1>(0, j) - linear).norm(), 1e-6) << "joint " << j;
      EXPECT_LT((jacobian.block<3, 1>(3, j) - angular).norm(), 1e-6) << "joint " << j;
    }
  }
}

TEST(PandaModel, PoseAndJacobianInOnePassAgree) {
  const PandaModel model;
  std::mt19937_64 rng(12);
  const JointVector q = random_joints(model, rng);
  Eigen::Isometry3d pose;
  Eigen::Matrix<double, 6, 7> jacobian;
  model.end_effector_pose_and_jacobian(q, &pose, &jacobian);
  expect_isometry_near(pose, model.end_effector_pose(q), 0.0);
  EXPECT_EQ((jacobian - model.jacobian(q)).norm(), 0.0);
}

TEST(PandaModel, LimitsAreThePublishedOnes) {
  const PandaModel model;
  EXPECT_DOUBLE_EQ(model.limits().lower[3], -3.0718);
  EXPECT_DOUBLE_EQ(model.limits().upper[3], -0.0698);
  EXPECT_DOUBLE_EQ(model.limits().upper[5], 3.7525);
  EXPECT_DOUBLE_EQ(model.limits().max_velocity[6], 2.61);
  EXPECT_DOUBLE_EQ(model.limits().max_acceleration[1], 7.5);
  JointVector q = PandaModel::home();
  q[3] = 0.0;  // joint 4 never straightens fully
  EXPECT_FALSE(model.within_limits(q));
  EXPECT_TRUE(model.within_limits(model.clamp_to_limits(q)));
  EXPECT_TRUE(model.within_limits(q, 0.1));
  q[3] = std::nan("");
  EXPECT_FALSE(model.within_limits(q, 1.0));
}

TEST(PandaModel, MaxReachBoundsEveryConfiguration) {
  const PandaModel model;
  std::mt19937_64 rng(13);
  double farthest = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const JointVector q = random_joints(model, rng);
    farthest = std::max(farthest,
                        (model.end_effector_pose(q).translation() - PandaModel::shoulder_position()).norm());
  }
  EXPECT_LE(farthest, PandaModel::max_reach());
  EXPECT_GT(farthest, 0.8 * PandaModel::max_reach());  // the bound is not absurdly loose
}

TEST(PandaModel, CollisionGeometryIsWellFormed) {
  const PandaModel model;
  const auto& geometry = model.collision_geometry();
  ASSERT_FALSE(geometry.empty());
  std::array<int, kNumLinkFrames> per_link{};
  for (const LinkGeometry& g : geometry) {
    EXPECT_FALSE(g.name.empty());
    ASSERT_GE(g.link, LinkGeometry::kWorld);
    ASSERT_LT(g.link, kNumLinkFrames);
    if (g.link >= 0) ++per_link[g.link];
    EXPECT_LT((g.offset.linear() * g.offset.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    switch (g.shape) {
      case LinkGeometry::kCapsule:
        EXPECT_GT(g.radius, 0.0);
        EXPECT_GT(g.length, 0.0);
        break;
      case LinkGeometry::kBox:
        EXPECT_GT(g.box_size.minCoeff(), 0.0);
        break;
      case LinkGeometry::kSphere:
        EXPECT_GT(g.radius, 0.0);
        break;
    }
  }
  for (int link = 0; link < kNumLinkFrames; ++link) EXPECT_GT(per_link[link], 0) << "link index " << link;
}

// Lowest point of a shape in world z, given its link pose.
double lowest_z(const LinkGeometry& g, const Eigen::Isometry3d& link_pose) {
  const Eigen::Isometry3d shape = link_pose * g.offset;
  const Eigen::Vector3d c = shape.translation();
  if (g.shape == LinkGeometry::kBox) {
    return c.z() - 0.5 * (shape.linear().row(2).cwiseAbs().dot(g.box_size));
  }
  const double half = 0.5 * g.length * std::abs(shape.linear()(2, 2));
  return c.z() - half - g.radius;
}

TEST(PandaModel, CollisionGeometryClearsTheTableAtHome) {
  const PandaModel model;
  const auto links = model.link_poses(PandaModel::home());
  for (const LinkGeometry& g : model.collision_geometry()) {
    const Eigen::Isometry3d pose = g.link == LinkGeometry::kWorld ? Eigen::Isometry3d::Identity() : links[g.link];
    EXPECT_GT(lowest_z(g, pose), 0.0) << g.name;
  }
}

// Distance from p to the segment [a, b].
double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

TEST(PandaModel, CapsulesCoverTheKinematicSkeleton) {
  // Conservative in the sense that matters most: every point of the kinematic skeleton (the segments joining
  // consecutive joint origins, through the a/d offsets) lies inside some capsule, sampled every 5 mm.
  const PandaModel model;
  std::mt19937_64 rng(17);
  for (int n = 0; n < 20; ++n) {
    const JointVector q = n == 0 ? PandaModel::home() : random_joints(model, rng);
    const auto links = model.link_poses(q);
    // Frame i's origin is frame i−1's origin + a_i x_{i−1} + d_i z_i: the skeleton bends at the a offsets.
    constexpr double kA[7] = {0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088};
    std::vector<Eigen::Vector3d> skeleton{PandaModel::shoulder_position() - Eigen::Vector3d(0, 0, 0.14)};
    for (int i = 1; i < 7; ++i) {
      if (kA[i] != 0.0) skeleton.push_back(links[i - 1].translation() + kA[i] * links[i - 1].linear().col(0));
      skeleton.push_back(links[i].translation());
    }
    for (std::size_t s = 0; s + 1 < skeleton.size(); ++s) {
      const int samples = 1 + static_cast<int>((skeleton[s + 1] - skeleton[s]).norm() / 0.005);
      for (int k = 0; k <= samples; ++k) {
        const Eigen::Vector3d p = skeleton[s] + (skeleton[s + 1] - skeleton[s]) * (static_cast<double>(k) / samples);
        bool covered = false;
        for (const LinkGeometry& g : model.collision_geometry()) {
          if (g.shape != LinkGeometry::kCapsule) continue;
          const Eigen::Isometry3d shape = links[g.link] * g.offset;
          const Eigen::Vector3d half = 0.5 * g.length * shape.linear().col(2);
          if (distance_to_segment(p, shape.translation() - half, shape.translation() + half) <= g.radius) {
            covered = true;
            break;
          }
        }
        EXPECT_TRUE(covered) << "skeleton segment " << s << " sample " << k << " at " << p.transpose();
      }
    }
  }
}

TEST(GripperGeometry, OpeningAndTravelAreInverse) {
  const GripperGeometry gripper;
  EXPECT_NEAR(gripper.opening_from_travel(0.0), 0.092 - 0.00635, 1e-12);
  EXPECT_NEAR(gripper.max_opening(), 0.096 - 0.00635, 1e-12);
  EXPECT_NEAR(gripper.min_opening(), 0.008 - 0.00635, 1e-12);
  for (double travel = -0.002; travel <= 0.042; travel += 0.004) {
    EXPECT_NEAR(gripper.travel_from_opening(gripper.opening_from_travel(travel)), travel, 1e-12);
  }
  EXPECT_NEAR(gripper.end_effector_offset, gripper.base_offset + gripper.pad_joint_z, 1e-12);
}

TEST(GripperGeometry, PadPosesLeaveTheRequestedGap) {
  const GripperGeometry gripper;
  for (double opening : {0.01, 0.05, 0.085}) {
    const auto pads = gripper.pad_poses_in_end_effector(opening);
    const double inner_gap = pads[1].translation().y() - pads[0].translation().y() - gripper.pad_size.y();
    EXPECT_NEAR(inner_gap, opening, 1e-12);
    EXPECT_LT(pads[0].translation().y(), 0.0);  // left pad on −y
    EXPECT_NEAR(pads[0].translation().z(), -0.01, 1e-12);
    EXPECT_NEAR(pads[0].translation().x(), 0.0, 1e-12);
  }
  // Out-of-range openings clamp to the pad travel limits.
  const auto wide = gripper.pad_poses_in_end_effector(1.0);
  EXPECT_NEAR(wide[1].translation().y(), 0.046 + 0.002, 1e-12);
  const auto shut = gripper.pad_poses_in_end_effector(-1.0);
  EXPECT_NEAR(shut[1].translation().y(), 0.046 - 0.042, 1e-12);
  EXPECT_NEAR(gripper.base_in_end_effector().translation().z(), -0.144, 1e-12);
}

TEST(GripperGeometry, BodyBoxesStayOutOfTheGraspGap) {
  const GripperGeometry gripper;
  const auto pads = gripper.pad_poses_in_end_effector(gripper.max_opening());
  const double outer_face = pads[1].translation().y() + 0.5 * gripper.pad_size.y();
  const Eigen::Isometry3d base_to_ee = gripper.base_in_end_effector();
  for (const LinkGeometry& box : gripper.body) {
    EXPECT_EQ(box.link, kHandFrame);
    ASSERT_EQ(box.shape, LinkGeometry::kBox);
    const Eigen::Vector3d c = base_to_ee * box.offset.translation();  // end-effector frame
    const double inner_y = std::abs(c.y()) - 0.5 * box.box_size.y();
    const double top_z = c.z() + 0.5 * box.box_size.z();  // end nearest the fingertips
    // Either entirely beside the pads (outside their outer faces) or entirely behind them (palm side).
    const double pad_palm_end = pads[1].translation().z() - 0.5 * gripper.pad_size.z();
    EXPECT_TRUE(inner_y >= outer_face - 1e-12 || top_z <= pad_palm_end + 1e-12) << box.name;
  }
}

}  // namespace
}  // namespace stap::motion
