#pragma once

/// @file
/// Primitive collision shapes attached to the arm's links.

#include <string>

#include <Eigen/Geometry>

namespace stap::motion {

/// One collision primitive rigidly attached to a link.
struct LinkGeometry {
  enum Shape { kCapsule, kBox, kSphere };

  /// Index into PandaModel::link_poses(): 0..6 = link1..link7, 7 = hand (gripper base = flange frame).
  /// kWorld (−1) marks the fixed base (link0), whose `offset` is already in the world frame.
  int link = 0;
  Shape shape = kCapsule;
  /// Shape frame in the link frame. A capsule's axis is the local z axis, centred on the origin; a box is
  /// centred on the origin and aligned with the local axes.
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  /// Capsule or sphere radius, metres (0 for boxes).
  double radius = 0.0;
  /// Capsule cylinder length between the two cap centres, metres (0 for spheres and boxes).
  double length = 0.0;
  /// Box full extents, metres (zero for capsules and spheres).
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();
  /// Human-readable name, e.g. "link4_elbow" (used in collision failure messages).
  std::string name;

  static constexpr int kWorld = -1;
};

/// A capsule whose cap centres are `from` and `to` (link frame). Precondition: from ≠ to.
LinkGeometry capsule_between(int link, const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius,
                             std::string name);

/// An axis-aligned box (link frame) centred at `center`.
LinkGeometry box_at(int link, const Eigen::Vector3d& center, const Eigen::Vector3d& size, std::string name);

}  // namespace stap::motion
