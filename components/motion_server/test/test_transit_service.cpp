// plan_transit in-process: replies for solved and unsolved queries, and every kind of bad input refused with
// a message naming the field.

#include <gtest/gtest.h>

#include <cmath>

#include "motion_server/transit_service.hpp"
#include "request_builders.hpp"
#include "stap_core/errors.hpp"

namespace motion_server {
namespace {

using namespace testing;

const MotionServerConfig kConfig;

void expect_invalid(const msg::PlanTransitRequest& request, const std::string& words) {
  try {
    plan_transit(request, kConfig);
    ADD_FAILURE() << "accepted; expected an error about " << words;
  } catch (const stap::InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(PlanTransit, AnswersATimedPathAroundTheWall) {
  msg::PlanTransitRequest request = wall_request();
  request.sample_period_s(0.01);
  const msg::PlanTransitReply reply = plan_transit(request, kConfig);
  ASSERT_EQ(reply.outcome(), "solved") << reply.outcome_message();
  EXPECT_FALSE(reply.straight_line());
  EXPECT_EQ(reply.planner(), "RRTConnect");
  ASSERT_GE(reply.waypoints().size(), 3u);
  EXPECT_DOUBLE_EQ(reply.waypoints().front().time_from_start_s(), 0.0);
  EXPECT_NEAR(reply.waypoints().back().time_from_start_s(), reply.duration_s(), 1e-12);
  for (int j = 0; j < 7; ++j) {
    EXPECT_NEAR(reply.waypoints().front().positions()[j], request.start_joints()[j], 1e-9);
    EXPECT_NEAR(reply.waypoints().back().positions()[j], request.goal_joints()[j], 1e-9);
    EXPECT_NEAR(reply.goal_joints()[j], request.goal_joints()[j], 1e-9);
  }
  for (std::size_t i = 1; i < reply.waypoints().size(); ++i) {
    EXPECT_GT(reply.waypoints()[i].time_from_start_s(), reply.waypoints()[i - 1].time_from_start_s());
  }
  ASSERT_GT(reply.samples().size(), reply.waypoints().size());
  const stap::motion::PandaModel model;
  for (const auto& p : reply.samples()) {
    for (int j = 0; j < 7; ++j) EXPECT_LE(std::abs(p.velocities()[j]), model.limits().max_velocity[j] * (1 + 1e-9));
  }
  EXPECT_NEAR(reply.samples().back().time_from_start_s(), reply.duration_s(), 1e-12);
  EXPECT_GT(reply.planning_time_s(), 0.0);
}

TEST(PlanTransit, PlansToPosesAndCarriesObjects) {
  msg::PlanTransitRequest request = wall_request();
  request.goal_kind(msg::TRANSIT_GOAL_POSE);
  request.goal_joints({});
  const Eigen::Isometry3d target = top_down(0.45, 0.25, 0.2, 0.3);
  request.goal_pose(pose_message(target));
  // Carry a small box held between the pads, 2 cm below the end effector.
  request.scene().objects().push_back(object("red_box", "box", {0.5, -0.25, 0.25}, {0.04, 0.04, 0.05}));
  request.attached_object("red_box");
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  grasp.translation() = Eigen::Vector3d(0, 0, 0.02);
  request.attached_object_in_end_effector(pose_message(grasp));
  request.gripper_opening(0.04);
  const msg::PlanTransitReply reply = plan_transit(request, kConfig);
  ASSERT_EQ(reply.outcome(), "solved") << reply.outcome_message();
  stap::motion::JointVector goal;
  for (int j = 0; j < 7; ++j) goal[j] = reply.goal_joints()[j];
  const stap::motion::PandaModel model;
  EXPECT_LT((model.end_effector_pose(goal).translation() - target.translation()).norm(), 1e-4);
}

TEST(PlanTransit, ReportsPlanningOutcomesThatAreNotErrors) {
  msg::PlanTransitRequest request = wall_request();
  request.goal_kind(msg::TRANSIT_GOAL_POSE);
  request.goal_pose(pose_message(top_down(1.6, 0.0, 0.3)));
  msg::PlanTransitReply reply = plan_transit(request, kConfig);
  EXPECT_EQ(reply.outcome(), "no_ik");
  EXPECT_FALSE(reply.outcome_message().empty());
  EXPECT_TRUE(reply.waypoints().empty());
  request.goal_pose(pose_message(top_down(0.5, 0.0, 0.2)));
  reply = plan_transit(request, kConfig);
  EXPECT_EQ(reply.outcome(), "goal_in_collision") << reply.outcome_message();
  request = wall_request();
  request.start_joints(joints_at(top_down(0.5, 0.0, 0.2)));
  reply = plan_transit(request, kConfig);
  EXPECT_EQ(reply.outcome(), "start_in_collision") << reply.outcome_message();
}

TEST(PlanTransit, RefusesBadInputNamingTheField) {
  auto r = wall_request();
  r.start_joints({0.0, -0.5, 0.0, -2.28, 0.0, 1.78});
  expect_invalid(r, "start_joints has 6 values");
  r = wall_request();
  r.goal_joints()[2] = std::nan("");
  expect_invalid(r, "goal_joints[2] is not finite");
  r = wall_request();
  r.goal_joints()[3] = 0.3;
  expect_invalid(r, "goal_joints[3]");
  r = wall_request();
  r.start_joints()[0] = 3.5;
  expect_invalid(r, "outside joint 1's limits");
  r = wall_request();
  r.goal_kind(msg::TRANSIT_GOAL_POSE);
  msg::Pose skewed = pose_message(top_down(0.5, 0.2, 0.3));
  skewed.orientation().w(3.0);
  r.goal_pose(skewed);
  expect_invalid(r, "goal_pose.orientation");
  r = wall_request();
  r.scene().objects()[1].kind("pyramid");
  expect_invalid(r, "scene.objects[1].kind");
  r = wall_request();
  r.scene().objects()[1].name("table");
  expect_invalid(r, "appears twice");
  r = wall_request();
  r.scene().objects()[1].box_size(vec({0.3, 0.0, 0.45}));
  expect_invalid(r, "positive for a box");
  r = wall_request();
  r.scene().objects()[1].position().z(std::numeric_limits<double>::infinity());
  expect_invalid(r, "scene.objects[1].position");
  r = wall_request();
  r.attached_object("ghost");
  expect_invalid(r, "attached_object 'ghost'");
  r = wall_request();
  r.planner("FMT");
  expect_invalid(r, "planner 'FMT'");
  r = wall_request();
  r.safety_margin(-0.01);
  expect_invalid(r, "safety_margin");
  r = wall_request();
  r.time_limit_s(1e6);
  expect_invalid(r, "time_limit_s");
  r = wall_request();
  r.sample_period_s(1e-6);
  expect_invalid(r, "sample_period_s");
  r = wall_request();
  r.gripper_opening(0.5);
  expect_invalid(r, "gripper_opening");
}

TEST(PlanTransit, HonoursThePlannerTheSeedAndTheMargin) {
  msg::PlanTransitRequest request = wall_request();
  request.planner("LBKPIECE1");
  const msg::PlanTransitReply other = plan_transit(request, kConfig);
  ASSERT_EQ(other.outcome(), "solved") << other.outcome_message();
  EXPECT_EQ(other.planner(), "LBKPIECE1");
  // RRTConnect (the default) is reproducible for a seed (transit_planner.hpp).
  request = wall_request();
  request.seed(7);
  const msg::PlanTransitReply a = plan_transit(request, kConfig);
  const msg::PlanTransitReply b = plan_transit(request, kConfig);
  ASSERT_EQ(a.outcome(), "solved") << a.outcome_message();
  ASSERT_EQ(a.waypoints().size(), b.waypoints().size());
  for (std::size_t i = 0; i < a.waypoints().size(); ++i) {
    EXPECT_EQ(a.waypoints()[i].positions(), b.waypoints()[i].positions()) << "same seed, same path";
  }
  // The wrist starts 2.7 cm from the wall: fine with the default 1 cm, too close for 5 cm.
  request = wall_request();
  request.start_joints(joints_at(top_down(0.5, -0.19, 0.25)));
  const msg::PlanTransitReply near = plan_transit(request, kConfig);
  EXPECT_EQ(near.outcome(), "solved") << near.outcome_message();
  request.safety_margin(0.05);
  const msg::PlanTransitReply wide = plan_transit(request, kConfig);
  EXPECT_EQ(wide.outcome(), "start_in_collision") << wide.outcome_message();
  EXPECT_NE(wide.outcome_message().find("wall"), std::string::npos) << wide.outcome_message();
}

}  // namespace
}  // namespace motion_server
