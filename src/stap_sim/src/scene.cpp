#include "stap_sim/scene.hpp"

#include <cmath>

#include "stap_core/errors.hpp"

namespace stap::sim {
namespace {

Pose pose_at(double x, double y, double z, double yaw) {
  Pose p;
  p.position = Eigen::Vector3d(x, y, z);
  p.orientation = yaw_quaternion(yaw);
  return p;
}

double uniform(std::mt19937_64& rng, double half_width) {
  if (half_width <= 0.0) return 0.0;
  return std::uniform_real_distribution<double>(-half_width, half_width)(rng);
}

}  // namespace

Eigen::Vector3d default_box_size(const std::string& name, const std::string& box_sizes) {
  const bool paper = box_sizes == kBoxSizesPaper;
  if (!paper && box_sizes != kBoxSizesHead) {
    throw InvalidArgumentError("unknown box-size table '" + box_sizes + "' (expected 'head' or 'paper')");
  }
  // Reference §1.3 (HEAD sizes match the real props since be31471; paper era at 9b6e518).
  if (name == "blue_box") return paper ? Eigen::Vector3d(0.05, 0.05, 0.10) : Eigen::Vector3d(0.05, 0.05, 0.106);
  if (name == "red_box") return paper ? Eigen::Vector3d(0.08, 0.055, 0.08) : Eigen::Vector3d(0.05, 0.05, 0.118);
  if (name == "yellow_box") return paper ? Eigen::Vector3d(0.07, 0.05, 0.065) : Eigen::Vector3d(0.057, 0.057, 0.066);
  if (name == "cyan_box") return paper ? Eigen::Vector3d(0.06, 0.05, 0.07) : Eigen::Vector3d(0.058, 0.058, 0.07);
  throw NotFoundError("no reference box called '" + name +
                      "' (expected blue_box, red_box, yellow_box or cyan_box)");
}

SceneObject make_table() {
  SceneObject table;
  table.name = "table";
  table.kind = ObjectKind::kTable;
  table.state.pose = pose_at(kTableCenterX, 0.0, -0.5 * kTableThickness, 0.0);
  return table;
}

SceneObject make_box(const std::string& name, const Eigen::Vector3d& size, double x, double y, double yaw,
                     double support_z) {
  SceneObject box;
  box.name = name;
  box.kind = ObjectKind::kBox;
  box.state = ObjectState::box_shaped(pose_at(x, y, support_z + 0.5 * size.z(), yaw), size);
  return box;
}

SceneObject make_hook(double x, double y, double yaw, const std::string& name) {
  SceneObject hook;
  hook.name = name;
  hook.kind = ObjectKind::kHook;
  hook.state = ObjectState::hook_shaped(pose_at(x, y, kHookRadius, yaw), kHookHeadLength, kHookHandleLength,
                                        kHookHandleY);
  return hook;
}

SceneObject make_rack(double x, double y, double yaw, const std::string& name) {
  SceneObject rack;
  rack.name = name;
  rack.kind = ObjectKind::kRack;
  rack.state = ObjectState::box_shaped(pose_at(x, y, kRackHeight, yaw),
                                       Eigen::Vector3d(kRackSizeX, kRackSizeY, kRackHeight));
  return rack;
}

LocalExtents local_extents(const SceneObject& object) {
  const ObjectState& s = object.state;
  switch (object.kind) {
    case ObjectKind::kTable:
      return {Eigen::Vector3d(-0.5 * kTableLengthX, -0.5 * kTableWidthY, -0.5 * kTableThickness),
              Eigen::Vector3d(0.5 * kTableLengthX, 0.5 * kTableWidthY, 0.5 * kTableThickness)};
    case ObjectKind::kBox:
      return {-0.5 * s.box_size, 0.5 * s.box_size};
    case ObjectKind::kHook: {
      const double handle = s.handle_length > 0 ? s.handle_length : kHookHandleLength;
      const double head = s.head_length > 0 ? s.head_length : kHookHeadLength;
      const Eigen::Vector3d half(0.5 * (handle + kHookRadius), 0.5 * (head + kHookRadius), kHookRadius);
      return {-half, half};
    }
    case ObjectKind::kRack: {
      const Eigen::Vector3d size = s.box_size.z() > 0 ? s.box_size : Eigen::Vector3d(kRackSizeX, kRackSizeY, kRackHeight);
      return {Eigen::Vector3d(-0.5 * size.x(), -0.5 * size.y(), -size.z()),
              Eigen::Vector3d(0.5 * size.x(), 0.5 * size.y(), 0.0)};
    }
  }
  return {};
}

std::vector<SceneObject> pick_scene(std::mt19937_64& rng, const CanonicalSceneOptions& o) {
  const double n = o.position_noise;
  return {make_table(),
          make_box("red_box", default_box_size("red_box", o.box_sizes), 0.50 + uniform(rng, n), uniform(rng, n),
                   uniform(rng, o.yaw_noise)),
          make_box("blue_box", default_box_size("blue_box", o.box_sizes), 0.45 + uniform(rng, n),
                   0.25 + uniform(rng, n), uniform(rng, o.yaw_noise))};
}

std::vector<SceneObject> place_scene(std::mt19937_64& rng, const CanonicalSceneOptions& o) {
  const double n = o.position_noise;
  // The rack in the workspace, turned by π/2 (reference `aligned(rack)` in the workspace).
  return {make_table(), make_rack(0.44, -0.33, M_PI / 2 + uniform(rng, 0.05)),
          make_box("red_box", default_box_size("red_box", o.box_sizes), 0.50 + uniform(rng, n),
                   0.10 + uniform(rng, n), uniform(rng, o.yaw_noise))};
}

std::vector<SceneObject> pull_scene(std::mt19937_64& rng, const CanonicalSceneOptions& o) {
  const double n = o.position_noise;
  return {make_table(), make_hook(0.45 + uniform(rng, n), -0.15 + uniform(rng, n), uniform(rng, 0.1 * o.yaw_noise)),
          make_box("red_box", default_box_size("red_box", o.box_sizes), 0.76 + uniform(rng, n),
                   0.05 + uniform(rng, n), uniform(rng, o.yaw_noise))};
}

std::vector<SceneObject> push_scene(std::mt19937_64& rng, const CanonicalSceneOptions& o) {
  const double n = o.position_noise;
  return {make_table(), make_rack(0.82, 0.0, uniform(rng, 0.05)),
          make_hook(0.46 + uniform(rng, n), -0.25 + uniform(rng, n), uniform(rng, 0.1 * o.yaw_noise)),
          make_box("red_box", default_box_size("red_box", o.box_sizes), 0.52 + uniform(rng, n),
                   uniform(rng, n), uniform(rng, o.yaw_noise))};
}

}  // namespace stap::sim
