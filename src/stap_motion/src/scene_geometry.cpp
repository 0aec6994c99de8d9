#include "stap_motion/scene_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "stap_core/errors.hpp"

namespace stap::motion {
namespace {

// Reference dimensions (stap_sim/scene.hpp holds the same numbers for the simulator; stap_sim's tests check
// that both build the same shapes).
constexpr double kTableSize[3] = {1.2, 0.9, 0.05};
constexpr double kHookRadius = 0.02;
constexpr double kHookHeadLength = 0.2;
constexpr double kHookHandleLength = 0.38;
constexpr double kRackSize[3] = {0.22, 0.32, 0.16};
constexpr double kRackThickness = 0.01;

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

LinkGeometry box_part(const std::string& name, const Eigen::Isometry3d& pose, const Eigen::Vector3d& size) {
  LinkGeometry g = box_at(LinkGeometry::kWorld, Eigen::Vector3d::Zero(), size, name);
  g.offset = pose;
  return g;
}

}  // namespace

std::vector<LinkGeometry> object_geometry(const SceneObject& object) {
  std::vector<LinkGeometry> parts;
  const ObjectState& s = object.state;
  const std::string& n = object.name;
  switch (object.kind) {
    case ObjectKind::kTable:
      parts.push_back(box_part(n + "/top", Eigen::Isometry3d::Identity(),
                               Eigen::Vector3d(kTableSize[0], kTableSize[1], kTableSize[2])));
      break;
    case ObjectKind::kBox:
      if (!(s.box_size.allFinite() && s.box_size.minCoeff() > 0.0)) {
        throw InvalidArgumentError("box '" + n + "' needs a positive, finite box_size");
      }
      parts.push_back(box_part(n, Eigen::Isometry3d::Identity(), s.box_size));
      break;
    case ObjectKind::kHook: {
      const double r = kHookRadius;
      const double handle = s.handle_length > 0 ? s.handle_length : kHookHandleLength;
      const double head = s.head_length > 0 ? s.head_length : kHookHeadLength;
      // handle_y = −1 (the reference): handle on the −y side, head reaching toward +y.
      const double side = s.handle_y > 0 ? -1.0 : 1.0;
      const double x_min = -0.5 * (handle + r);
      const double handle_y = side * (r - 0.5 * (head + r));
      const double joint_x = x_min + handle;
      // Overall lengths include the caps, so the cylinders are 2r shorter (at least 0.1 mm, as the simulator).
      const double handle_half = 0.5 * std::max(handle - 2 * r, 1e-4);
      const double handle_mid = x_min + 0.5 * handle;
      parts.push_back(capsule_between(LinkGeometry::kWorld, {handle_mid - handle_half, handle_y, 0.0},
                                      {handle_mid + handle_half, handle_y, 0.0}, r, n + "/handle"));
      const double head_half = 0.5 * std::max(head - 2 * r, 1e-4);
      const double head_mid = handle_y + side * 0.5 * head;
      parts.push_back(capsule_between(LinkGeometry::kWorld, {joint_x, head_mid - head_half, 0.0},
                                      {joint_x, head_mid + head_half, 0.0}, r, n + "/head"));
      LinkGeometry joint;
      joint.link = LinkGeometry::kWorld;
      joint.shape = LinkGeometry::kSphere;
      joint.offset = translation(joint_x, handle_y, 0.0);
      joint.radius = r;
      joint.name = n + "/joint";
      parts.push_back(joint);
      break;
    }
    case ObjectKind::kRack: {
      const double t = kRackThickness;
      const double sx = s.box_size.x() > 0 ? s.box_size.x() : kRackSize[0];
      const double sy = s.box_size.y() > 0 ? s.box_size.y() : kRackSize[1];
      const double sz = s.box_size.z() > 0 ? s.box_size.z() : kRackSize[2];
      // Legs of negative height would abort the process inside ODE (found by src/stap_fuzz/targets/motion_requests).
      if (!(sz > 2 * t)) {
        throw InvalidArgumentError("rack '" + n + "' needs a box_size z above " + std::to_string(2 * t) +
                                   " m (its top plate and bars)");
      }
      parts.push_back(box_part(n + "/top", translation(0, 0, -0.5 * t), {sx, sy, t}));
      const double leg_height = sz - 2 * t;
      int leg = 0;
      for (double lx : {-1.0, 1.0}) {
        for (double ly : {-1.0, 1.0}) {
          parts.push_back(box_part(n + "/leg_" + std::to_string(leg++),
                                   translation(lx * 0.5 * (sx - t), ly * 0.5 * (sy - t), -t - 0.5 * leg_height),
                                   {t, t, leg_height}));
        }
      }
      int bar = 0;
      for (double ly : {-1.0, 1.0}) {
        parts.push_back(box_part(n + "/bar_" + std::to_string(bar++),
                                 translation(0, ly * 0.5 * (sy - t), -sz + 0.5 * t), {sx, t, t}));
      }
      break;
    }
  }
  return parts;
}

double bounding_radius(const LinkGeometry& part) {
  switch (part.shape) {
    case LinkGeometry::kBox: return 0.5 * part.box_size.norm();
    case LinkGeometry::kCapsule: return 0.5 * part.length + part.radius;
    case LinkGeometry::kSphere: return part.radius;
  }
  return 0.0;
}

}  // namespace stap::motion
