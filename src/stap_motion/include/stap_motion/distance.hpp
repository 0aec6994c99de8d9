#pragma once

/// @file
/// Signed distance between two convex collision primitives (boxes, capsules, spheres).
///
/// Each primitive is a convex core (a box, a segment, a point) swept by a radius (0 for boxes). Apart cores:
/// GJK on the cores gives their exact distance (the cores are polytopes, so it terminates exactly), minus both
/// radii — exact for every pair, including shallow penetrations of capsules and spheres. Overlapping cores:
/// the penetration depth reported by ODE's dCollide (the separating-axis depth for boxes), negated.

#include <Eigen/Geometry>

#include "stap_motion/link_geometry.hpp"

namespace stap::motion {

struct DistanceResult {
  /// > 0: the gap between the shapes; < 0: minus the penetration depth [m].
  double distance = 0.0;
  /// Nearest points on each shape (world frame) when apart; the deepest contact point on both when not.
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();
};

/// Signed distance between part `a` placed at `frame_a · a.offset` and part `b` at `frame_b · b.offset`
/// (frames in the world; the parts' `link` fields are ignored).
DistanceResult signed_distance(const LinkGeometry& a, const Eigen::Isometry3d& frame_a, const LinkGeometry& b,
                               const Eigen::Isometry3d& frame_b);

}  // namespace stap::motion
