#include "stap_sim/place_position.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "stap_sim/scene.hpp"

namespace stap::sim {

Eigen::Vector2d place_position_xy(const SceneObject& target, const Pose& target_pose, double x, double y) {
  if (target.kind == ObjectKind::kTable) return {0.28 + 0.5 * (x + 1.0) * (0.70 - 0.28), 0.449 * y};
  const LocalExtents e = local_extents(target);
  const Eigen::Vector3d local(e.min.x() + 0.5 * (x + 1.0) * (e.max.x() - e.min.x()),
                              e.min.y() + 0.5 * (y + 1.0) * (e.max.y() - e.min.y()), 0.0);
  return (target_pose.position + target_pose.orientation * local).head<2>();
}

bool workspace_admits(const Eigen::Vector2d& xy, double workspace_x_min, double workspace_radius) {
  return xy.x() >= workspace_x_min && std::hypot(xy.x(), xy.y()) < workspace_radius;
}

}  // namespace stap::sim
