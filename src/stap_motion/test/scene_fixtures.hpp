#pragma once

// Hand-built tabletop scenes for the collision and planning tests (stap_motion cannot use stap_sim's scene
// builders: stap_sim depends on it). Same frames as stap_sim/scene.hpp.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stap_core/object_state.hpp"

namespace stap::motion::testing {

inline Pose pose_at(double x, double y, double z, double yaw = 0.0) {
  Pose p;
  p.position = Eigen::Vector3d(x, y, z);
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

inline SceneObject table() {
  SceneObject t;
  t.name = "table";
  t.kind = ObjectKind::kTable;
  t.state.pose = pose_at(0.3, 0.0, -0.025);
  return t;
}

/// A box of `size` standing on the table (or centred at z when given).
inline SceneObject box(const std::string& name, const Eigen::Vector3d& size, double x, double y, double yaw = 0.0) {
  SceneObject b;
  b.name = name;
  b.kind = ObjectKind::kBox;
  b.state = ObjectState::box_shaped(pose_at(x, y, 0.5 * size.z(), yaw), size);
  return b;
}

inline SceneObject hook(double x, double y, double yaw = 0.0, double z = 0.02) {
  SceneObject h;
  h.name = "hook";
  h.kind = ObjectKind::kHook;
  h.state = ObjectState::hook_shaped(pose_at(x, y, z, yaw), 0.2, 0.38, -1.0);
  return h;
}

inline SceneObject rack(double x, double y, double yaw = 0.0) {
  SceneObject r;
  r.name = "rack";
  r.kind = ObjectKind::kRack;
  r.state = ObjectState::box_shaped(pose_at(x, y, 0.16, yaw), Eigen::Vector3d(0.22, 0.32, 0.16));
  return r;
}

/// Top-down end-effector pose (gripper pointing down, yawed).
inline Eigen::Isometry3d top_down(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

}  // namespace stap::motion::testing
