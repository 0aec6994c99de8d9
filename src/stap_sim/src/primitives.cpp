#include "primitives.hpp"

#include <cmath>
#include <cstdio>

#include "stap_sim/place_position.hpp"
#include "stap_sim/scene.hpp"

namespace stap::sim::detail {
namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buffer[200];
  std::snprintf(buffer, sizeof(buffer), fmt, a, b, c);
  return buffer;
}

Eigen::Isometry3d make_pose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = orientation.toRotationMatrix();
  t.translation() = position;
  return t;
}

Eigen::Isometry3d at_height(Eigen::Isometry3d pose, double z) {
  pose.translation().z() = z;
  return pose;
}

/// Objects that are not arguments (the table included; check_not_moved skips static objects).
std::vector<bool> non_arguments(const World& world, std::initializer_list<int> arguments) {
  std::vector<bool> watch(world.object_count(), true);
  for (int a : arguments) {
    if (a >= 0) watch[a] = false;
  }
  return watch;
}

std::string where(const Eigen::Vector3d& p) { return format("(%.3f, %.3f)", p.x(), p.y()); }

/// The lowest point of the pads below the end-effector point when the gripper points down [m].
double pad_reach_below(const motion::GripperGeometry& g) { return g.pad_box_z + 0.5 * g.pad_size.z(); }

}  // namespace

bool footprints_overlap(const SceneObject& a, const Pose& pose_a, const SceneObject& b, const Pose& pose_b) {
  // Separating-axis test of two oriented rectangles in the xy plane.
  struct Rect {
    Eigen::Vector2d center;
    Eigen::Vector2d axis[2];
    double half[2];
  };
  const auto rect = [](const SceneObject& o, const Pose& p) {
    const LocalExtents e = local_extents(o);
    const Eigen::Matrix3d r = p.orientation.toRotationMatrix();
    const Eigen::Vector3d local_center = 0.5 * (e.min + e.max);
    Rect out;
    out.center = (p.position + r * local_center).head<2>();
    const double yaw = yaw_of(p.orientation);
    out.axis[0] = Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    out.axis[1] = Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
    out.half[0] = 0.5 * (e.max.x() - e.min.x());
    out.half[1] = 0.5 * (e.max.y() - e.min.y());
    return out;
  };
  const Rect ra = rect(a, pose_a);
  const Rect rb = rect(b, pose_b);
  const Eigen::Vector2d d = rb.center - ra.center;
  for (const Rect* r : {&ra, &rb}) {
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d& axis = r->axis[k];
      const double pa = ra.half[0] * std::abs(ra.axis[0].dot(axis)) + ra.half[1] * std::abs(ra.axis[1].dot(axis));
      const double pb = rb.half[0] * std::abs(rb.axis[0].dot(axis)) + rb.half[1] * std::abs(rb.axis[1].dot(axis));
      if (std::abs(d.dot(axis)) > pa + pb) return false;
    }
  }
  return true;
}

void run_pick(Episode& ep, const PrimitiveArguments& args, const std::array<double, 4>& p) {
  World& world = ep.world();
  const SimulationConfig& cfg = ep.config();
  const int obj = args.first;
  if (world.held_object() >= 0) {
    ep.fail(FailureReason::kAlreadyHolding, "pick " + ep.name(obj) + ": already holding " + ep.name(world.held_object()));
    return;
  }
  const Pose object = ep.pose(obj);
  if (cfg.workspace_precheck && !ep.in_workspace(object.position)) {
    ep.fail(FailureReason::kOutOfWorkspace,
            ep.name(obj) + " at " + where(object.position) + " is outside the workspace (x >= 0.40, r < 0.70)");
    return;
  }
  // Command position = object position + R_obj · (x, y, z); top-down, yawed by θ relative to the object.
  Eigen::Vector3d position = object.position + object.orientation * Eigen::Vector3d(p[0], p[1], p[2]);
  // The reference arm stalls on the table; a kinematic one would pass through, so stop the pads above it.
  const double table_top = 0.0;
  position.z() = std::max(position.z(), table_top + pad_reach_below(world.model().gripper()) + cfg.min_pad_clearance);
  double yaw = yaw_of(object.orientation) + p[3];
  Eigen::Isometry3d contact = make_pose(position, top_down_quaternion(yaw));
  Eigen::Isometry3d pre = at_height(contact, cfg.pre_pose_height);
  // The two-finger gripper is symmetric: when the wrist cannot turn to θ, the same grasp exists at θ + π.
  if (!ep.reachable(pre)) {
    yaw += M_PI;
    contact = make_pose(position, top_down_quaternion(yaw));
    pre = at_height(contact, cfg.pre_pose_height);
    if (!ep.reachable(pre)) {
      ep.fail(FailureReason::kIkFailure, "no IK solution for the pre-grasp pose above " + ep.name(obj));
      return;
    }
  }
  const std::vector<bool> others = non_arguments(world, {args.first, args.second});
  if (!ep.free_move(pre, "the pre-grasp pose above " + ep.name(obj))) return;
  if (!ep.check_not_moved(others)) return;
  MotionChecks approach;
  approach.collision_watch = others;
  if (!ep.linear_move(contact, cfg.hand_speed, approach, "the approach to " + ep.name(obj))) return;
  if (!ep.grasp_object(obj)) return;
  if (!ep.linear_move(pre, cfg.hand_speed, MotionChecks{}, "the lift of " + ep.name(obj))) return;
  if (!ep.check_not_moved(others)) return;
  ep.settle(cfg.settle_timeout);
}

void run_place(Episode& ep, const PrimitiveArguments& args, const std::array<double, 4>& p) {
  World& world = ep.world();
  const SimulationConfig& cfg = ep.config();
  const int obj = args.first;
  const int target = args.second;
  if (world.held_object() != obj) {
    ep.fail(FailureReason::kNotHolding,
            "place " + ep.name(obj) + ": not in hand (" +
                (world.held_object() >= 0 ? "holding " + ep.name(world.held_object()) : std::string("hand empty")) +
                ")");
    return;
  }
  const SceneObject& target_spec = world.object(target).spec;
  const Pose target_pose = ep.pose(target);
  const double top = world.object_aabb(target).max().z();
  const Eigen::Vector2d xy = place_position_xy(target_spec, target_pose, p[0], p[1]);
  const double target_yaw = target_spec.kind == ObjectKind::kTable ? 0.0 : yaw_of(target_pose.orientation);
  // z: height of the end-effector point above the target's top surface.
  const Eigen::Isometry3d contact =
      make_pose(Eigen::Vector3d(xy.x(), xy.y(), top + p[2]), top_down_quaternion(target_yaw + p[3]));
  const Eigen::Isometry3d pre = at_height(contact, cfg.pre_pose_height);
  if (cfg.workspace_precheck && !ep.in_workspace(pre.translation())) {
    ep.fail(FailureReason::kOutOfWorkspace,
            "place pose " + where(pre.translation()) + " on " + ep.name(target) + " is outside the workspace");
    return;
  }
  const std::vector<bool> others = non_arguments(world, {obj, target});
  if (!ep.free_move(pre, "the pre-place pose above " + ep.name(target))) return;
  if (!ep.check_not_moved(others)) return;
  MotionChecks approach;
  approach.collision_watch = others;
  approach.guard_held = true;
  if (!ep.linear_move(contact, cfg.hand_speed, approach, "the approach to " + ep.name(target))) return;
  const double gap = world.object_aabb(obj).min().z() - top;
  if (gap > cfg.place_release_distance) {
    ep.fail(FailureReason::kDroppedTooHigh,
            ep.name(obj) + format(" would be dropped from %.3f m above ", gap) + ep.name(target));
    return;
  }
  if (!ep.release()) return;
  if (!ep.check_not_moved(others)) return;
  if (!ep.linear_move(pre, cfg.hand_speed, MotionChecks{}, "the retreat from " + ep.name(target))) return;
  if (!ep.check_not_moved(others)) return;
  ep.settle(cfg.settle_timeout);

  const Eigen::AlignedBox3d box = world.object_aabb(obj);
  if (box.max().z() < 0.0) {
    ep.fail(FailureReason::kFellBelowTable, ep.name(obj) + " fell below the table");
    return;
  }
  if (!ep.upright(obj)) {
    ep.fail(FailureReason::kNotUpright, ep.name(obj) + " is not upright after the place", false);
    return;
  }
  const double target_top_now = world.object_aabb(target).max().z();
  if (box.min().z() < target_top_now - cfg.aabb_epsilon) {
    ep.fail(FailureReason::kNotOnTarget,
            ep.name(obj) + " is not on " + ep.name(target) +
                format(" (bottom at z = %.3f, target top %.3f)", box.min().z(), target_top_now),
            false);
    return;
  }
  if (target_spec.kind != ObjectKind::kTable) {
    // "Stable on the target": the object's centre must rest above the target's footprint.
    const Pose now = ep.pose(obj);
    const Pose tp = ep.pose(target);
    const LocalExtents e = local_extents(target_spec);
    const Eigen::Vector3d local = tp.orientation.inverse() * (now.position - tp.position);
    if (local.x() < e.min.x() || local.x() > e.max.x() || local.y() < e.min.y() || local.y() > e.max.y()) {
      ep.fail(FailureReason::kNotOnTarget, ep.name(obj) + " is not resting on " + ep.name(target), false);
    }
  }
}

namespace {

/// Poses shared by Pull and Push: the polar frame at the target (x along base → target).
struct DragPoses {
  Eigen::Isometry3d pre, reach, end, post;
  double radius = 0.0;
};

DragPoses drag_poses(Episode& ep, int target, double r_reach, double r_drag, double y, double theta) {
  const SimulationConfig& cfg = ep.config();
  const Pose t = ep.pose(target);
  const double phi = std::atan2(t.position.y(), t.position.x());
  const Eigen::Vector3d u(std::cos(phi), std::sin(phi), 0.0);
  const Eigen::Vector3d n(-std::sin(phi), std::cos(phi), 0.0);
  Eigen::Vector3d reach = t.position + r_reach * u + y * n;
  reach.z() = cfg.hook_drag_height;
  const Eigen::Vector3d end = reach + r_drag * u;
  const Eigen::Quaterniond hook_orientation = yaw_quaternion(phi + theta);
  // The gripper pose is the desired hook pose composed with the current hook-to-gripper transform.
  const Eigen::Isometry3d hook_to_ee = ep.grasp().inverse();
  DragPoses out;
  out.reach = make_pose(reach, hook_orientation) * hook_to_ee;
  out.end = make_pose(end, hook_orientation) * hook_to_ee;
  out.pre = at_height(out.reach, cfg.pre_pose_height);
  out.post = at_height(out.end, cfg.pre_pose_height);
  out.radius = t.position.head<2>().norm();
  return out;
}

/// A drag with the hook on the compliant grasp (SimulationConfig::drag_stiffness); rigid again afterwards, while
/// the hand is at rest, so the lift that follows carries the hook as before.
bool compliant_drag(Episode& ep, const Eigen::Isometry3d& target, const std::string& what) {
  const SimulationConfig& cfg = ep.config();
  ep.world().set_grasp_compliance(cfg.drag_stiffness, cfg.drag_damping);
  const bool moved = ep.linear_move(target, cfg.drag_speed, MotionChecks{}, what);
  ep.world().set_grasp_compliance(0.0, 0.0);
  return moved;
}

bool holding_hook(Episode& ep, int hook, const char* skill) {
  const int held = ep.world().held_object();
  if (held == hook) return true;
  return ep.fail(FailureReason::kNotHolding,
                 std::string(skill) + ": " + ep.name(hook) + " is not in hand (" +
                     (held >= 0 ? "holding " + ep.name(held) : std::string("hand empty")) + ")");
}

}  // namespace

void run_pull(Episode& ep, const PrimitiveArguments& args, const std::array<double, 4>& p) {
  World& world = ep.world();
  const SimulationConfig& cfg = ep.config();
  const int target = args.first;
  const int hook = args.second;
  if (!holding_hook(ep, hook, "pull")) return;
  if (ep.pose(target).position.x() < 0.0) {
    ep.fail(FailureReason::kBehindBase, ep.name(target) + " is behind the robot base (x < 0)");
    return;
  }
  const DragPoses poses = drag_poses(ep, target, p[0], p[1], p[2], p[3]);
  const bool checks = !cfg.pull_push_allow_collisions;
  const std::vector<bool> others = non_arguments(world, {target, hook});
  if (!ep.free_move(poses.pre, "the pre-pull pose behind " + ep.name(target))) return;
  if (checks && !ep.check_not_moved(others)) return;
  MotionChecks approach;
  if (checks) {
    approach.collision_watch = others;
    for (int i = 0; i < world.object_count(); ++i) {
      if (world.object(i).spec.kind == ObjectKind::kTable) approach.collision_watch[i] = false;
    }
  }
  if (!ep.linear_move(poses.reach, cfg.hand_speed, approach, "the reach around " + ep.name(target))) return;
  if (!ep.upright(target)) {
    ep.fail(FailureReason::kNotUpright, ep.name(target) + " was knocked over by the reach");
    return;
  }
  if (!compliant_drag(ep, poses.end, "the pull of " + ep.name(target))) return;
  if (checks && !ep.check_not_moved(others)) return;
  if (!ep.linear_move(poses.post, cfg.hand_speed, MotionChecks{}, "the lift after the pull")) return;
  if (checks && !ep.check_not_moved(others)) return;
  ep.settle(cfg.settle_timeout);

  const Pose now = ep.pose(target);
  if (!ep.upright(target)) {
    ep.fail(FailureReason::kNotUpright, ep.name(target) + " is not upright after the pull");
    return;
  }
  if (!ep.in_workspace(now.position)) {
    ep.fail(FailureReason::kNotInWorkspace, ep.name(target) + " at " + where(now.position) +
                                                " is not in the workspace after the pull");
    return;
  }
  const double r = now.position.head<2>().norm();
  if (!(r < poses.radius - cfg.min_pull_distance)) {
    ep.fail(FailureReason::kInsufficientMotion,
            ep.name(target) + format(" moved only %.3f m toward the base (needs %.3f)", poses.radius - r,
                                     cfg.min_pull_distance));
  }
}

void run_push(Episode& ep, const PrimitiveArguments& args, const std::array<double, 4>& p) {
  World& world = ep.world();
  const SimulationConfig& cfg = ep.config();
  const int target = args.first;
  const int hook = args.second;
  const int rack = args.third;
  if (!holding_hook(ep, hook, "push")) return;
  const DragPoses poses = drag_poses(ep, target, p[0], p[1], p[2], p[3]);
  const bool checks = !cfg.pull_push_allow_collisions;
  const std::vector<bool> others = non_arguments(world, {target, hook, rack});
  // The movement check covers the rack(s) as well (reference); in the paper era only the rack.
  std::vector<bool> moved_watch = checks ? others : std::vector<bool>(world.object_count(), false);
  for (int i = 0; i < world.object_count(); ++i) {
    if (world.object(i).spec.kind == ObjectKind::kRack) moved_watch[i] = true;
  }
  if (!ep.free_move(poses.pre, "the pre-push pose behind " + ep.name(target))) return;
  if (!ep.check_not_moved(moved_watch)) return;
  MotionChecks approach;
  if (checks) approach.collision_watch = others;
  if (!ep.linear_move(poses.reach, cfg.hand_speed, approach, "the reach behind " + ep.name(target))) return;
  if (!ep.upright(target)) {
    ep.fail(FailureReason::kNotUpright, ep.name(target) + " was knocked over by the reach");
    return;
  }
  if (!compliant_drag(ep, poses.end, "the push of " + ep.name(target))) return;
  if (!ep.check_not_moved(moved_watch)) return;
  const Pose now = ep.pose(target);
  const double r = now.position.head<2>().norm();
  if (!(r > poses.radius + cfg.min_push_distance)) {
    ep.fail(FailureReason::kInsufficientMotion,
            ep.name(target) + format(" moved only %.3f m away from the base (needs %.3f)", r - poses.radius,
                                     cfg.min_push_distance));
    return;
  }
  if (rack >= 0) {
    const Pose rack_pose = ep.pose(rack);
    const bool below_top = world.object_aabb(target).max().z() <= world.object_aabb(rack).max().z();
    if (!below_top || !footprints_overlap(world.object(target).spec, now, world.object(rack).spec, rack_pose)) {
      ep.fail(FailureReason::kNotUnderRack, ep.name(target) + " at " + where(now.position) + " is not under " +
                                                ep.name(rack));
      return;
    }
  }
  if (!compliant_drag(ep, poses.reach, "the retreat from " + ep.name(target))) return;
  if (!ep.upright(target)) {
    ep.fail(FailureReason::kNotUpright, ep.name(target) + " is not upright after the push");
    return;
  }
  if (!ep.linear_move(poses.pre, cfg.hand_speed, MotionChecks{}, "the lift after the push")) return;
  // The reference does not wait here; we do, so that the snapshot (which has no velocities) is at rest.
  ep.settle(cfg.settle_timeout);
}

}  // namespace stap::sim::detail
