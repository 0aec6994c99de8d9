// Collision checking: object shapes, signed distances against analytic values, the checker's margin,
// self-collision filtering, the attached object, and the motion-check displacement bound.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scene_fixtures.hpp"
#include "stap_core/errors.hpp"
#include "stap_motion/collision_checker.hpp"
#include "stap_motion/distance.hpp"
#include "stap_motion/inverse_kinematics.hpp"
#include "stap_motion/scene_geometry.hpp"

namespace stap::motion {
namespace {

using namespace testing;

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

Eigen::Isometry3d rotated(const Eigen::Isometry3d& t, double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d r = t;
  r.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return r;
}

LinkGeometry box_shape(const Eigen::Vector3d& size) { return box_at(LinkGeometry::kWorld, {0, 0, 0}, size, "box"); }
LinkGeometry capsule_z(double radius, double length) {
  return capsule_between(LinkGeometry::kWorld, {0, 0, -0.5 * length}, {0, 0, 0.5 * length}, radius, "capsule");
}
LinkGeometry sphere(double radius) {
  LinkGeometry s;
  s.link = LinkGeometry::kWorld;
  s.shape = LinkGeometry::kSphere;
  s.radius = radius;
  s.name = "sphere";
  return s;
}

// Exact distance from a point to an axis-aligned box centred at the origin.
double point_box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  const Eigen::Vector3d outside = (p.cwiseAbs() - half).cwiseMax(0.0);
  return outside.norm();
}

const JointVector kHome = PandaModel::home();

TEST(ObjectGeometry, HookPartsAreWhereTheSimulatorPutsThem) {
  const auto parts = object_geometry(hook(0.0, 0.0));
  ASSERT_EQ(parts.size(), 3u);
  // Handle: overall 0.38 along x at (−0.01, −0.09, 0); head: overall 0.2 along y at (0.18, 0.01, 0); sphere at
  // the joint (0.18, −0.09, 0); radius 0.02.
  EXPECT_EQ(parts[0].shape, LinkGeometry::kCapsule);
  EXPECT_TRUE(parts[0].offset.translation().isApprox(Eigen::Vector3d(-0.01, -0.09, 0.0), 1e-12));
  EXPECT_NEAR(std::abs((parts[0].offset.linear() * Eigen::Vector3d::UnitZ()).x()), 1.0, 1e-12);
  EXPECT_NEAR(parts[0].length + 2 * parts[0].radius, 0.38, 1e-12);
  EXPECT_TRUE(parts[1].offset.translation().isApprox(Eigen::Vector3d(0.18, 0.01, 0.0), 1e-12));
  EXPECT_NEAR(std::abs((parts[1].offset.linear() * Eigen::Vector3d::UnitZ()).y()), 1.0, 1e-12);
  EXPECT_NEAR(parts[1].length + 2 * parts[1].radius, 0.2, 1e-12);
  EXPECT_EQ(parts[2].shape, LinkGeometry::kSphere);
  EXPECT_TRUE(parts[2].offset.translation().isApprox(Eigen::Vector3d(0.18, -0.09, 0.0), 1e-12));
  for (const auto& p : parts) EXPECT_DOUBLE_EQ(p.radius, 0.02);
}

TEST(ObjectGeometry, RackHasATopFourLegsAndTwoBarsWithinItsBoundingBox) {
  const auto parts = object_geometry(rack(0.0, 0.0));
  ASSERT_EQ(parts.size(), 7u);
  Eigen::AlignedBox3d bounds;
  for (const auto& p : parts) {
    ASSERT_EQ(p.shape, LinkGeometry::kBox);
    bounds.extend(p.offset.translation() + 0.5 * p.box_size);
    bounds.extend(p.offset.translation() - 0.5 * p.box_size);
  }
  // Frame = centre of the top face: the rack spans z ∈ [−0.16, 0].
  EXPECT_TRUE(bounds.min().isApprox(Eigen::Vector3d(-0.11, -0.16, -0.16), 1e-12));
  EXPECT_TRUE(bounds.max().isApprox(Eigen::Vector3d(0.11, 0.16, 0.0), 1e-12));
  EXPECT_THROW(object_geometry(box("flat", {0.05, 0.0, 0.05}, 0.5, 0.0)), InvalidArgumentError);
}

TEST(SignedDistance, MatchesAnalyticValuesForSeparatedPrimitives) {
  const LinkGeometry cube = box_shape({0.2, 0.2, 0.2});
  // Sphere above a face, beside an edge, off a corner.
  EXPECT_NEAR(signed_distance(sphere(0.05), at(0, 0, 0.2), cube, at(0, 0, 0)).distance, 0.05, 1e-9);
  EXPECT_NEAR(signed_distance(sphere(0.05), at(0.2, 0.2, 0), cube, at(0, 0, 0)).distance,
              std::sqrt(2.0) * 0.1 - 0.05, 1e-9);
  EXPECT_NEAR(signed_distance(sphere(0.01), at(0.2, 0.2, 0.2), cube, at(0, 0, 0)).distance,
              std::sqrt(3.0) * 0.1 - 0.01, 1e-9);
  // Capsule lying parallel above a face.
  const LinkGeometry stick = capsule_z(0.02, 0.3);
  EXPECT_NEAR(signed_distance(stick, rotated(at(0, 0, 0.15), M_PI / 2, Eigen::Vector3d::UnitY()), cube, at(0, 0, 0))
                  .distance,
              0.15 - 0.1 - 0.02, 1e-9);
  // A tilted capsule against a rotated box: reference by dense sampling of the segment (point-box distance is
  // exact), minus the radius.
  const Eigen::Isometry3d capsule_pose = rotated(at(0.25, 0.05, 0.12), 0.7, Eigen::Vector3d(1, 2, 0.5));
  const Eigen::Isometry3d box_pose = rotated(at(0.0, 0.0, 0.0), 0.4, Eigen::Vector3d(0.2, 0.3, 1.0));
  double reference = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 200000; ++k) {
    const double s = -0.15 + 0.3 * k / 200000.0;
    const Eigen::Vector3d p = capsule_pose * Eigen::Vector3d(0, 0, s);
    reference = std::min(reference, point_box_distance(box_pose.inverse() * p, Eigen::Vector3d(0.1, 0.1, 0.1)));
  }
  reference -= 0.02;
  ASSERT_GT(reference, 0.0);
  EXPECT_NEAR(signed_distance(stick, capsule_pose, cube, box_pose).distance, reference, 1e-6);
  // Two skew capsules: the segments' common perpendicular is 0.3 long (along z).
  const LinkGeometry rod = capsule_z(0.03, 0.4);
  const auto along_x = rotated(at(0, 0, 0), M_PI / 2, Eigen::Vector3d::UnitY());
  const auto along_y = rotated(at(0.05, -0.02, 0.3), M_PI / 2, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(signed_distance(rod, along_x, rod, along_y).distance, 0.3 - 0.06, 1e-9);
  // Boxes offset diagonally (edge to edge) and a box turned 45° over a face (edge down).
  EXPECT_NEAR(signed_distance(cube, at(0.25, 0.3, 0), cube, at(0, 0, 0)).distance, std::hypot(0.05, 0.1), 1e-9);
  const auto turned = rotated(at(0, 0, 0.3), M_PI / 4, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(signed_distance(cube, turned, cube, at(0, 0, 0)).distance, 0.3 - 0.1 - 0.1 * std::sqrt(2.0), 1e-9);
}

TEST(SignedDistance, GivesPenetrationDepthsForOverlappingPrimitives) {
  const LinkGeometry cube = box_shape({0.2, 0.2, 0.2});
  // Sphere and capsule cores still outside the box: exact through GJK.
  EXPECT_NEAR(signed_distance(sphere(0.05), at(0, 0, 0.147), cube, at(0, 0, 0)).distance, -0.003, 1e-9);
  const LinkGeometry stick = capsule_z(0.02, 0.3);
  EXPECT_NEAR(signed_distance(stick, rotated(at(0, 0, 0.11), M_PI / 2, Eigen::Vector3d::UnitY()), cube, at(0, 0, 0))
                  .distance,
              -0.01, 1e-9);
  // Box into box by 5 mm along z (ODE's separating-axis depth), within 2 mm.
  EXPECT_NEAR(signed_distance(cube, at(0.03, 0.02, 0.195), cube, at(0, 0, 0)).distance, -0.005, 2e-3);
  // A capsule whose core is inside the box: depth along the shortest way out, within 2 mm.
  EXPECT_NEAR(signed_distance(stick, rotated(at(0, 0, 0.09), M_PI / 2, Eigen::Vector3d::UnitY()), cube, at(0, 0, 0))
                  .distance,
              -0.03, 2e-3);
}

// The lowest point of the pads at `q` (they are the lowest robot parts when the gripper points down).
double lowest_pad_point(const PandaModel& model, const JointVector& q, double opening) {
  const Eigen::Isometry3d ee = model.end_effector_pose(q);
  double lowest = std::numeric_limits<double>::infinity();
  for (const Eigen::Isometry3d& pad : model.gripper().pad_poses_in_end_effector(opening)) {
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1 ? 0.5 : -0.5) * model.gripper().pad_size.x(),
                                   (c & 2 ? 0.5 : -0.5) * model.gripper().pad_size.y(),
                                   (c & 4 ? 0.5 : -0.5) * model.gripper().pad_size.z());
      lowest = std::min(lowest, (ee * pad * corner).z());
    }
  }
  return lowest;
}

TEST(CollisionChecker, SignedDistanceToABoxBelowTheGripperIsAnalytic) {
  const PandaModel model;
  const double pad_bottom = lowest_pad_point(model, kHome, 0.085);
  const Eigen::Vector3d ee = model.end_effector_pose(kHome).translation();
  for (double gap : {0.003, 0.02, 0.07}) {
    // A wide, thin slab centred under the hand with its top `gap` below the pads.
    SceneObject slab = box("slab", {0.3, 0.3, 0.02}, ee.x(), ee.y());
    slab.state.pose.position.z() = pad_bottom - gap - 0.01;
    CollisionChecker checker(model, {slab}, {});
    const ClearanceReport c = checker.signed_distance(kHome);
    EXPECT_NEAR(c.distance, gap, 2e-3) << "gap " << gap;
    EXPECT_NEAR(c.distance, gap, 1e-6) << "gap " << gap;
    EXPECT_EQ(c.object, "slab");
    EXPECT_NE(c.robot_part.find("pad"), std::string::npos) << c.robot_part;
    // The margin decides: 1 cm margin flags gaps under 1 cm, contact-only checking flags nothing.
    EXPECT_EQ(checker.in_collision(kHome), gap < 0.01) << "gap " << gap;
    checker.set_margin(0.0);
    EXPECT_FALSE(checker.in_collision(kHome)) << "gap " << gap;
  }
}

TEST(CollisionChecker, SignedDistanceToALinkCapsuleIsAnalytic) {
  // A small box beside link1's vertical capsule (axis x = y = 0, z ∈ [0.143, 0.283], radius 0.075), its face
  // 3 cm from the capsule surface.
  const PandaModel model;
  SceneObject block = box("block", {0.05, 0.05, 0.05}, 0.075 + 0.03 + 0.025, 0.0);
  block.state.pose.position.z() = 0.2;
  CollisionChecker checker(model, {block}, {});
  const ClearanceReport c = checker.signed_distance(kHome);
  EXPECT_NEAR(c.distance, 0.03, 1e-6);
  EXPECT_EQ(c.robot_part, "link1");
  // And against the hook's capsule handle lying under the left pad.
  const Eigen::Isometry3d ee = model.end_effector_pose(kHome);
  const Eigen::Vector3d left_pad = ee * model.gripper().pad_poses_in_end_effector(0.085)[0].translation();
  const double pad_bottom = lowest_pad_point(model, kHome, 0.085);
  // Handle axis at hook-local y = −0.09: put it right under the left pad, 4 cm below the pad bottom.
  SceneObject h = hook(left_pad.x() + 0.05, left_pad.y() + 0.09, 0.0, pad_bottom - 0.04 - 0.02);
  CollisionChecker hook_checker(model, {h}, {});
  const ClearanceReport ch = hook_checker.signed_distance(kHome);
  EXPECT_NEAR(ch.distance, 0.04, 2e-3);
  EXPECT_NEAR(ch.distance, 0.04, 1e-6);
  EXPECT_EQ(ch.object, "hook");
}

TEST(CollisionChecker, ReportsTheCollidingPairAndIgnoresWhatItIsTold) {
  const PandaModel model;
  const Eigen::Vector3d ee = model.end_effector_pose(kHome).translation();
  const SceneObject blocker = box("blocker", {0.1, 0.1, 0.1}, ee.x(), ee.y());
  std::vector<SceneObject> scene{table(), blocker};
  scene[1].state.pose.position.z() = ee.z();
  CollisionChecker checker(model, scene, {});
  const CollisionReport r = checker.check(kHome);
  EXPECT_TRUE(r.collision);
  EXPECT_EQ(r.object, "blocker");
  EXPECT_FALSE(r.self_collision);
  CollisionCheckerOptions options;
  options.ignored_objects = {"blocker"};
  CollisionChecker ignoring(model, scene, options);
  EXPECT_FALSE(ignoring.in_collision(kHome));
  options.ignored_objects = {"ghost"};
  EXPECT_THROW(CollisionChecker(model, scene, options), InvalidArgumentError);
  CollisionCheckerOptions bad;
  bad.margin = -0.01;
  EXPECT_THROW(CollisionChecker(model, scene, bad), InvalidArgumentError);
}

TEST(CollisionChecker, HomeIsFreeAndAFoldedArmSelfCollides) {
  const PandaModel model;
  CollisionChecker checker(model, {table()}, {});
  EXPECT_FALSE(checker.in_collision(kHome)) << checker.check(kHome).robot_part << " / " << checker.check(kHome).object;
  // The elbow folded shut with the wrist bent back: the hand comes down onto the upper arm and base.
  int self = 0;
  std::mt19937_64 rng(2);
  for (int n = 0; n < 4000; ++n) {
    JointVector q;
    for (int j = 0; j < 7; ++j) {
      q[j] = std::uniform_real_distribution<double>(model.limits().lower[j], model.limits().upper[j])(rng);
    }
    const CollisionReport r = checker.check(q);
    if (r.collision && r.self_collision) {
      ++self;
      EXPECT_NE(r.robot_part, r.object);
    }
  }
  EXPECT_GT(self, 40) << "random configurations should self-collide now and then";
  CollisionCheckerOptions no_self;
  no_self.self_collision = false;
  CollisionChecker env_only(model, {}, no_self);
  JointVector folded = kHome;
  folded[1] = 1.7;
  folded[3] = -3.0;
  folded[5] = 3.7;
  EXPECT_FALSE(env_only.in_collision(folded));
}

TEST(CollisionChecker, CarriesTheAttachedObjectAndDropsItFromTheScene) {
  const PandaModel model;
  const Eigen::Isometry3d ee = model.end_effector_pose(kHome);
  // The hook held by its handle (hook-local (−0.1, −0.09, 0) at the end effector, 3 cm below it along the
  // gripper's z), the pads closed on the handle's 4 cm diameter.
  const Eigen::Isometry3d hook_in_ee = at(0.1, -0.09, 0.03) * rotated(at(0, 0, 0), M_PI, Eigen::Vector3d::UnitX());
  SceneObject h = hook(0, 0);
  h.state.pose = Pose::from_isometry(ee * hook_in_ee);
  CollisionCheckerOptions options;
  options.gripper_opening = 0.04;
  CollisionChecker checker(model, {table(), h}, options);
  EXPECT_TRUE(checker.in_collision(kHome)) << "the closed pads touch the hook lying there";
  checker.attach(AttachedObject{h, hook_in_ee});
  EXPECT_FALSE(checker.in_collision(kHome)) << checker.check(kHome).robot_part << " / " << checker.check(kHome).object;
  // Carried down to 4.5 cm above the table, the hook (its bottom 5 cm below the end effector) hits the table
  // while the pads (1.9 cm below) still clear it by more than the margin.
  Eigen::Isometry3d low = ee;
  low.translation().z() = 0.045;
  const IkResult ik = solve_ik(model, low, kHome);
  ASSERT_TRUE(ik.ok()) << ik.message;
  const CollisionReport r = checker.check(ik.joints);
  ASSERT_TRUE(r.collision);
  EXPECT_EQ(r.object, "table");
  EXPECT_EQ(r.robot_part.rfind("hook/", 0), 0u) << r.robot_part;
  checker.detach();
  EXPECT_TRUE(checker.in_collision(kHome)) << "detached, the hook is back in the scene";
}

TEST(CollisionChecker, DisplacementBoundCoversEveryPointOfArmAndLoad) {
  const PandaModel model;
  CollisionChecker checker(model, {}, {});
  AttachedObject held{hook(0, 0), at(0.1, 0.09, 0.0)};
  checker.attach(held);
  // Sample points: box corners and capsule end caps of every arm part, the pads and the hook.
  std::vector<std::pair<int, Eigen::Vector3d>> points;  // (frame, point in frame)
  for (const LinkGeometry& g : model.collision_geometry()) {
    if (g.link < 0) continue;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d s((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
      const Eigen::Vector3d local = g.shape == LinkGeometry::kBox
                                        ? Eigen::Vector3d(0.5 * g.box_size.cwiseProduct(s))
                                        : Eigen::Vector3d(g.radius * s.x(), g.radius * s.y(), s.z() * (0.5 * g.length + g.radius));
      points.emplace_back(g.link, g.offset * local);
    }
  }
  const Eigen::Isometry3d ee_in_hand = model.gripper().base_in_end_effector().inverse();
  for (const LinkGeometry& g : object_geometry(held.object)) {
    points.emplace_back(kHandFrame, ee_in_hand * held.object_in_end_effector * g.offset.translation());
  }
  std::mt19937_64 rng(11);
  for (int n = 0; n < 300; ++n) {
    JointVector a, b;
    for (int j = 0; j < 7; ++j) {
      std::uniform_real_distribution<double> u(model.limits().lower[j], model.limits().upper[j]);
      a[j] = u(rng);
      b[j] = a[j] + 0.3 * std::uniform_real_distribution<double>(-1, 1)(rng);
    }
    const double bound = checker.max_displacement(a, b);
    const auto pa = model.link_poses(a);
    const auto pb = model.link_poses(b);
    for (const auto& [frame, p] : points) {
      EXPECT_LE((pb[frame] * p - pa[frame] * p).norm(), bound + 1e-12);
    }
  }
  EXPECT_GT(checker.lever_arms()[0], checker.lever_arms()[6]);
}

}  // namespace
}  // namespace stap::motion
