#pragma once

// Builders of PlanTransitRequest messages for the motion_server tests.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stap_core/geometry.hpp"
#include "stap_interfaces/msg/Motion.h"
#include "stap_motion/inverse_kinematics.hpp"

namespace motion_server::testing {

namespace msg = stap::msg;

inline msg::Vector3 vec(const Eigen::Vector3d& v) {
  msg::Vector3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}

inline msg::Pose pose_message(const Eigen::Isometry3d& t) {
  msg::Pose p;
  p.position(vec(t.translation()));
  const Eigen::Quaterniond q(t.linear());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  p.orientation().w(q.w());
  return p;
}

inline msg::ObjectState object(const std::string& name, const std::string& kind, const Eigen::Vector3d& position,
                               const Eigen::Vector3d& size = Eigen::Vector3d::Zero(), double yaw = 0.0) {
  msg::ObjectState o;
  o.name(name);
  o.kind(kind);
  o.position(vec(position));
  o.axis_angle(vec(Eigen::Vector3d(0, 0, yaw)));
  o.box_size(vec(size));
  if (kind == "hook") {
    o.head_length(0.2);
    o.handle_length(0.38);
    o.handle_y(-1.0);
  }
  return o;
}

/// Table plus a 45 cm wall across the table in front of the robot.
inline msg::WorldState wall_scene() {
  msg::WorldState s;
  s.objects().push_back(object("table", "table", {0.3, 0.0, -0.025}));
  s.objects().push_back(object("wall", "box", {0.5, 0.0, 0.225}, {0.3, 0.04, 0.45}));
  return s;
}

inline Eigen::Isometry3d top_down(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = stap::top_down_quaternion(yaw).toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

inline std::vector<double> joints_at(const Eigen::Isometry3d& pose) {
  const stap::motion::PandaModel model;
  const auto ik = stap::motion::solve_ik(model, pose, stap::motion::PandaModel::home());
  return std::vector<double>(ik.joints.data(), ik.joints.data() + 7);
}

/// Around the wall, from y = −0.25 to y = +0.25 at z = 0.25.
inline msg::PlanTransitRequest wall_request() {
  msg::PlanTransitRequest r;
  r.start_joints(joints_at(top_down(0.5, -0.25, 0.25)));
  r.goal_kind(msg::TRANSIT_GOAL_JOINTS);
  r.goal_joints(joints_at(top_down(0.5, 0.25, 0.25)));
  r.scene(wall_scene());
  r.goal_pose(pose_message(Eigen::Isometry3d::Identity()));
  r.attached_object_in_end_effector(pose_message(Eigen::Isometry3d::Identity()));
  return r;
}

}  // namespace motion_server::testing
