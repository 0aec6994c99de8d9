#include "stap_motion/link_geometry.hpp"

#include <utility>

namespace stap::motion {

LinkGeometry capsule_between(int link, const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius,
                             std::string name) {
  LinkGeometry geometry;
  geometry.link = link;
  geometry.shape = LinkGeometry::kCapsule;
  const Eigen::Vector3d axis = to - from;
  geometry.length = axis.norm();
  geometry.radius = radius;
  geometry.offset = Eigen::Isometry3d::Identity();
  geometry.offset.translation() = 0.5 * (from + to);
  // Any frame whose z is the axis will do (a capsule is symmetric about it). Built directly rather than with
  // Quaterniond::FromTwoVectors, whose antiparallel branch pulls in an SVD for a case that cannot matter here.
  const Eigen::Vector3d z = axis / geometry.length;
  const Eigen::Vector3d x = z.unitOrthogonal();
  geometry.offset.linear().col(0) = x;
  geometry.offset.linear().col(1) = z.cross(x);
  geometry.offset.linear().col(2) = z;
  geometry.name = std::move(name);
  return geometry;
}

LinkGeometry box_at(int link, const Eigen::Vector3d& center, const Eigen::Vector3d& size, std::string name) {
  LinkGeometry geometry;
  geometry.link = link;
  geometry.shape = LinkGeometry::kBox;
  geometry.offset = Eigen::Isometry3d::Identity();
  geometry.offset.translation() = center;
  geometry.box_size = size;
  geometry.name = std::move(name);
  return geometry;
}

}  // namespace stap::motion
