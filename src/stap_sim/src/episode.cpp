#include "episode.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "stap_motion/inverse_kinematics.hpp"
#include "stap_sim/place_position.hpp"

namespace stap::sim::detail {
namespace {

constexpr double kPeakSlope = 1.875;  // max of d/dτ minimum_jerk
// Cap on the Cartesian rotation rate of linear moves [rad/s].
constexpr double kMaxAngularSpeed = 3.0;
// Largest joint change between two physics steps accepted on a Cartesian path [rad]: more means the
// tracking jumped branches near a singularity.
constexpr double kMaxJointStep = 0.15;

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), fmt, a, b, c);
  return buffer;
}

// Collision queries for the planner, over the episode's world with the current grasp.
class WorldCollisionQuery final : public CollisionQuery {
 public:
  WorldCollisionQuery(World& world, const std::array<double, 2>& pads, const Eigen::Isometry3d& held_in_hand)
      : world_(world), pads_(pads), held_in_hand_(held_in_hand) {}

  std::optional<std::string> collides(const motion::JointVector& joints) override {
    return world_.check_collision(world_.robot_frame(joints, pads_), held_in_hand_);
  }

  double check_resolution(const motion::JointVector& from, const motion::JointVector& to) const override {
    const double travel =
        (world_.model().end_effector_pose(to).translation() - world_.model().end_effector_pose(from).translation())
            .norm();
    const double joint = (to - from).cwiseAbs().maxCoeff();
    // Both the hand travel and (for long wrist turns) the joint travel bound the spacing.
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(travel / world_.config().path_check_resolution,
                                                                  joint / 0.05))));
    return joint / n;
  }

  std::optional<FreeSpaceScene> scene() const override {
    FreeSpaceScene scene;
    scene.objects.reserve(world_.object_count());
    for (int i = 0; i < world_.object_count(); ++i) {
      SceneObject object = world_.object(i).spec;
      object.state.pose = world_.object_pose(i);
      scene.objects.push_back(std::move(object));
    }
    const motion::GripperGeometry& gripper = world_.model().gripper();
    if (world_.held_object() >= 0) {
      scene.held_object = world_.object(world_.held_object()).spec.name;
      scene.held_in_end_effector = gripper.base_in_end_effector() * held_in_hand_;
    }
    scene.gripper_opening = gripper.opening_from_travel(0.5 * (pads_[0] + pads_[1]));
    return scene;
  }

 private:
  World& world_;
  std::array<double, 2> pads_;
  Eigen::Isometry3d held_in_hand_;
};

// Exact comparison (the seed is reused only for the very pose it was solved for). Spelled out because
// Isometry3d::isApprox trips a GCC 12 -Wmaybe-uninitialized false positive under -march=native (AVX-512).
bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return a.translation() == b.translation() && a.linear() == b.linear();
}

}  // namespace

double minimum_jerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

Episode::Episode(World& world, const WorldSnapshot& start, FreeSpacePlanner& planner)
    : world_(world), config_(world.config()), model_(world.model()), planner_(planner) {
  for (int i = 0; i < 7; ++i) joints_[i] = start.arm_joints[i];
  const double travel = model_.gripper().travel_from_opening(start.gripper_opening);
  pad_travel_ = {travel, travel};
  initial_.reserve(world_.object_count());
  for (int i = 0; i < world_.object_count(); ++i) initial_.push_back(world_.object_pose(i));
  if (world_.held_object() >= 0) {
    grasp_ = start.grasp_transform.isometry();
  }
}

bool Episode::fail(FailureReason reason, std::string message, bool truncated) {
  if (failure_ == FailureReason::kNone) {
    failure_ = reason;
    message_ = std::move(message);
    truncated_ = truncated;
  }
  return false;
}

Eigen::Isometry3d Episode::end_effector() const { return model_.end_effector_pose(joints_); }

bool Episode::in_workspace(const Eigen::Vector3d& p) const {
  return workspace_admits(p.head<2>(), config_.workspace_x_min, config_.workspace_radius);
}

bool Episode::upright(int object) const {
  const Pose p = pose(object);
  return (p.orientation * Eigen::Vector3d::UnitZ()).z() >= config_.upright_cos;
}

bool Episode::check_not_moved(const std::vector<bool>& watch) {
  for (int i = 0; i < world_.object_count(); ++i) {
    if (!watch[i] || world_.object(i).is_static) continue;
    const Pose now = pose(i);
    const double d = (now.position - initial_[i].position).norm();
    const double a = rotation_angle_between(now.orientation, initial_[i].orientation);
    if (d >= config_.moved_distance || a >= config_.moved_angle) {
      return fail(FailureReason::kObjectMoved,
                  name(i) + format(" moved by %.3f m and %.1f deg", d, a * 180.0 / M_PI));
    }
  }
  return true;
}

bool Episode::track(const Eigen::Isometry3d& target, int iterations, motion::JointVector* q, double* position_error,
                    double* orientation_error) const {
  Eigen::Isometry3d pose;
  Eigen::Matrix<double, 6, 7> jacobian;
  Eigen::Matrix<double, 6, 1> error;
  for (int it = 0; it <= iterations; ++it) {
    model_.end_effector_pose_and_jacobian(*q, &pose, &jacobian);
    error.head<3>() = target.translation() - pose.translation();
    error.tail<3>() = rotation_log(target.linear() * pose.linear().transpose());
    *position_error = error.head<3>().norm();
    *orientation_error = error.tail<3>().norm();
    if (it == iterations || (*position_error < 1e-7 && *orientation_error < 1e-7)) break;
    // Damped least squares: small damping keeps the line straight away from singularities.
    constexpr double kDamping2 = 1e-6;
    const Eigen::Matrix<double, 6, 6> jjt =
        jacobian * jacobian.transpose() + kDamping2 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 7, 1> step = jacobian.transpose() * jjt.ldlt().solve(error);
    *q = model_.clamp_to_limits(*q + step);
  }
  return *position_error <= config_.ik_position_tolerance && *orientation_error <= config_.ik_orientation_tolerance;
}

bool Episode::cartesian_path(const Eigen::Isometry3d& target, double peak_speed,
                             std::vector<motion::JointVector>* path) {
  const Eigen::Isometry3d start = end_effector();
  const double distance = (target.translation() - start.translation()).norm();
  const Eigen::Quaterniond q0(start.linear());
  const Eigen::Quaterniond q1(target.linear());
  const double angle = q0.angularDistance(q1);
  const double duration =
      std::max(kPeakSlope * distance / peak_speed, kPeakSlope * angle / kMaxAngularSpeed);
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / config_.time_step)));
  path->clear();
  path->reserve(steps + 1);
  path->push_back(joints_);
  motion::JointVector q = joints_;
  for (int k = 1; k <= steps; ++k) {
    const double s = minimum_jerk(static_cast<double>(k) / steps);
    Eigen::Isometry3d waypoint = Eigen::Isometry3d::Identity();
    waypoint.linear() = q0.slerp(s, q1).toRotationMatrix();
    waypoint.translation() = start.translation() + s * (target.translation() - start.translation());
    double pe = 0.0, oe = 0.0;
    const motion::JointVector previous = q;
    // Two Newton steps per waypoint track the line; the last waypoint gets more to land exactly.
    const bool ok = track(waypoint, k == steps ? 20 : 2, &q, &pe, &oe);
    if (!ok || (q - previous).cwiseAbs().maxCoeff() > kMaxJointStep) {
      return false;
    }
    path->push_back(q);
  }
  return true;
}

bool Episode::run_trajectory(const std::vector<motion::JointVector>& path, const MotionChecks& checks,
                             const std::string& what, bool* guarded) {
  if (guarded != nullptr) *guarded = false;
  RobotFrame now = world_.robot_frame(path.front(), pad_travel_);
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    RobotFrame next = world_.robot_frame(path[k + 1], pad_travel_);
    world_.drive_robot(now, next);
    world_.step();
    joints_ = path[k + 1];
    bool guard_hit = false;
    if (!check_step(checks, what, &guard_hit)) {
      world_.hold_robot(next);
      return false;
    }
    now = std::move(next);
    if (guard_hit) {
      if (guarded != nullptr) *guarded = true;
      break;
    }
  }
  world_.hold_robot(now);
  return true;
}

bool Episode::check_step(const MotionChecks& checks, const std::string& what, bool* guard_hit) {
  const int held = world_.held_object();
  const auto actor_name = [&](const ContactRecord& c) {
    return c.by_held ? name(held) : std::string("hand (") + c.robot_part->name + ")";
  };
  for (const ContactRecord& c : world_.contacts()) {
    if (!c.by_held && c.object == checks.releasing) continue;
    const double force = c.force();
    if (c.depth > config_.jam_depth || force > config_.jam_force) {
      return fail(FailureReason::kJammed,
                  actor_name(c) + " jammed against " + name(c.object) + " during " + what +
                      format(" (depth %.4f m, force %.1f N)", c.depth, force));
    }
    if (!checks.collision_watch.empty() && checks.collision_watch[c.object]) {
      return fail(FailureReason::kCollision, actor_name(c) + " touched " + name(c.object) + " during " + what);
    }
    if (checks.guard_held && c.by_held && force > config_.guard_force) *guard_hit = true;
  }
  for (int i = 0; i < world_.object_count(); ++i) {
    if (!world_.object_finite(i)) {
      return fail(FailureReason::kPhysicsError, "simulation blew up at " + name(i) + " during " + what);
    }
  }
  return true;
}

bool Episode::reachable(const Eigen::Isometry3d& target) {
  motion::IkOptions options;
  options.position_tolerance = std::min(1e-4, config_.ik_position_tolerance);
  const motion::IkResult ik = motion::solve_ik(model_, target, joints_, options);
  if (!ik.ok()) return false;
  ik_seed_ = ik.joints;
  ik_seed_target_ = target;
  have_ik_seed_ = true;
  return true;
}

bool Episode::free_move(const Eigen::Isometry3d& target, const std::string& what) {
  motion::JointVector goal;
  if (have_ik_seed_ && same_pose(ik_seed_target_, target)) {
    goal = ik_seed_;
  } else {
    motion::IkOptions options;
    options.position_tolerance = std::min(1e-4, config_.ik_position_tolerance);
    const motion::IkResult ik = motion::solve_ik(model_, target, joints_, options);
    if (!ik.ok()) return fail(FailureReason::kIkFailure, "no IK solution for " + what + ": " + ik.message);
    goal = ik.joints;
  }
  have_ik_seed_ = false;
  const int held = world_.held_object();
  const Eigen::Isometry3d held_in_hand =
      held >= 0 ? world_.hand_pose().inverse() * pose(held).isometry() : Eigen::Isometry3d::Identity();
  WorldCollisionQuery query(world_, pad_travel_, held_in_hand);
  const FreeSpacePath plan = planner_.plan(model_, joints_, goal, query);
  if (!plan.ok) {
    return fail(FailureReason::kNoCollisionFreePath,
                "no collision-free path to " + what +
                    (plan.blocking_object.empty() ? std::string() : " (blocked by " + plan.blocking_object + ")") +
                    (plan.message.empty() ? std::string() : ": " + plan.message));
  }
  // Time-parameterise each segment with a minimum-jerk profile bounded by joint and hand speed.
  std::vector<motion::JointVector> path{joints_};
  motion::JointVector from = joints_;
  for (std::size_t w = 1; w < plan.waypoints.size(); ++w) {
    const motion::JointVector& to = plan.waypoints[w];
    const double joint = (to - from).cwiseAbs().maxCoeff();
    const double hand =
        (model_.end_effector_pose(to).translation() - model_.end_effector_pose(from).translation()).norm();
    const double duration =
        std::max(kPeakSlope * joint / config_.joint_speed, kPeakSlope * hand / config_.hand_speed);
    const int steps = std::max(1, static_cast<int>(std::ceil(duration / config_.time_step)));
    for (int k = 1; k <= steps; ++k) {
      path.push_back(from + minimum_jerk(static_cast<double>(k) / steps) * (to - from));
    }
    from = to;
  }
  return run_trajectory(path, MotionChecks{}, what, nullptr);
}

bool Episode::linear_move(const Eigen::Isometry3d& target, double peak_speed, const MotionChecks& checks,
                          const std::string& what, bool* guarded) {
  std::vector<motion::JointVector> path;
  if (!cartesian_path(target, peak_speed, &path)) {
    return fail(FailureReason::kIkFailure, "no IK solution along the straight path of " + what);
  }
  return run_trajectory(path, checks, what, guarded);
}

bool Episode::grasp_object(int object) {
  const motion::GripperGeometry& g = model_.gripper();
  const double step = config_.finger_close_speed * config_.time_step;
  std::array<bool, 2> stopped{false, false};
  std::array<bool, 2> on_object{false, false};
  std::array<bool, 2> inward{false, false};
  const int max_steps = static_cast<int>(std::ceil((g.pad_travel_max - g.pad_travel_min) / step)) + 5;
  dContactGeom contacts[8];
  for (int k = 0; k < max_steps && !(stopped[0] && stopped[1]); ++k) {
    std::array<double, 2> next = pad_travel_;
    for (int p = 0; p < 2; ++p) {
      if (!stopped[p]) next[p] = std::min(pad_travel_[p] + step, g.pad_travel_max);
    }
    const RobotFrame now = world_.robot_frame(joints_, pad_travel_);
    const RobotFrame after = world_.robot_frame(joints_, next);
    world_.drive_robot(now, after);
    world_.step();
    pad_travel_ = next;
    for (int i = 0; i < world_.object_count(); ++i) {
      if (!world_.object_finite(i)) return fail(FailureReason::kPhysicsError, "simulation blew up while grasping");
    }
    // The closing direction of each pad in the world: left pad (−y) moves toward +y of the end effector.
    const Eigen::Vector3d y_axis = after.end_effector.linear().col(1);
    for (int p = 0; p < 2; ++p) {
      if (stopped[p]) continue;
      const Eigen::Vector3d closing = p == 0 ? y_axis : Eigen::Vector3d(-y_axis);
      for (dGeomID geom : world_.object(object).geoms) {
        const int n = dCollide(world_.pad_geom(p), geom, 8, contacts, sizeof(dContactGeom));
        for (int c = 0; c < n; ++c) {
          on_object[p] = true;
          // dCollide(pad, object) normals point from the object toward the pad (ode_notes P8).
          const Eigen::Vector3d toward_object(-contacts[c].normal[0], -contacts[c].normal[1], -contacts[c].normal[2]);
          if (toward_object.dot(closing) >= config_.grasp_normal_cos) inward[p] = true;
        }
      }
      // A pad that hits something else stops too (the grasp test below then fails).
      for (const ContactRecord& c : world_.contacts()) {
        if (!c.by_held && c.robot_part != nullptr && c.robot_part->role == GeomRole::kPad &&
            c.robot_part->pad == p && c.object != object) {
          stopped[p] = true;
        }
      }
      if (on_object[p] || pad_travel_[p] >= g.pad_travel_max) stopped[p] = true;
    }
  }
  world_.hold_robot(world_.robot_frame(joints_, pad_travel_));
  const bool closed_fully = pad_travel_[0] >= g.pad_travel_max || pad_travel_[1] >= g.pad_travel_max;
  if (closed_fully) return fail(FailureReason::kGraspFailed, "fingers closed fully: missed " + name(object));
  if (!on_object[0] || !on_object[1]) {
    return fail(FailureReason::kGraspFailed, "pads blocked before both touched " + name(object));
  }
  if (!inward[0] || !inward[1]) {
    return fail(FailureReason::kGraspFailed, "pad contact normals on " + name(object) + " are not inward");
  }
  world_.attach(object);
  grasp_ = end_effector().inverse() * pose(object).isometry();
  return true;
}

bool Episode::release() {
  MotionChecks checks;
  checks.releasing = world_.held_object();
  world_.detach();
  const motion::GripperGeometry& g = model_.gripper();
  const double open = g.travel_from_opening(kGripperOpenOpening);
  const double step = config_.finger_open_speed * config_.time_step;
  while (pad_travel_[0] > open || pad_travel_[1] > open) {
    std::array<double, 2> next;
    for (int p = 0; p < 2; ++p) next[p] = std::max(open, pad_travel_[p] - step);
    world_.drive_robot(world_.robot_frame(joints_, pad_travel_), world_.robot_frame(joints_, next));
    world_.step();
    pad_travel_ = next;
    bool ignored = false;
    if (!check_step(checks, "release", &ignored)) return false;
  }
  world_.hold_robot(world_.robot_frame(joints_, pad_travel_));
  return true;
}

void Episode::settle(double timeout) {
  world_.hold_robot(world_.robot_frame(joints_, pad_travel_));
  const long max_steps = static_cast<long>(std::ceil(timeout / config_.time_step));
  int quiet = 0;
  const int held = world_.held_object();
  for (long k = 0; k <= max_steps; ++k) {
    bool all_rest = true;
    bool all_asleep = true;
    for (int i = 0; i < world_.object_count(); ++i) {
      if (world_.object(i).is_static || i == held) continue;
      if (!world_.object_enabled(i)) continue;
      // Something that fell off the table falls forever: it is not going to come to rest.
      if (pose(i).position.z() < -0.1) continue;
      all_asleep = false;
      if (world_.linear_speed(i) >= config_.settle_linear || world_.angular_speed(i) >= config_.settle_angular) {
        all_rest = false;
      }
    }
    if (all_asleep) return;
    quiet = all_rest ? quiet + 1 : 0;
    if (quiet >= config_.settle_steps || k == max_steps) return;
    world_.step();
  }
}

WorldSnapshot Episode::snapshot(const WorldSnapshot& start) const {
  WorldSnapshot s = start;
  for (int i = 0; i < world_.object_count(); ++i) {
    if (!world_.object(i).is_static) s.objects[i].state.pose = pose(i);
  }
  for (int i = 0; i < 7; ++i) s.arm_joints[i] = joints_[i];
  const Eigen::Isometry3d ee = end_effector();
  s.end_effector = Pose::from_isometry(ee);
  s.gripper_opening = model_.gripper().opening_from_travel(0.5 * (pad_travel_[0] + pad_travel_[1]));
  const int held = world_.held_object();
  if (held >= 0) {
    s.held_object = name(held);
    // The actual relative pose now (not the one at grasp time), so the snapshot is self-consistent.
    s.grasp_transform = Pose::from_isometry(ee.inverse() * pose(held).isometry());
  } else {
    s.held_object.clear();
    s.grasp_transform = Pose{};
  }
  return s;
}

}  // namespace stap::sim::detail

namespace stap::sim {

FreeSpacePath StraightLineJointPlanner::plan(const motion::PandaModel& model, const motion::JointVector& start,
                                             const motion::JointVector& goal, CollisionQuery& query) {
  FreeSpacePath path;
  const double spacing = query.check_resolution(start, goal);
  const double joint = (goal - start).cwiseAbs().maxCoeff();
  const int n = spacing > 0 ? std::max(1, static_cast<int>(std::ceil(joint / spacing - 1e-9))) : 1;
  for (int k = 1; k <= n; ++k) {
    const motion::JointVector q = start + (static_cast<double>(k) / n) * (goal - start);
    if (!model.within_limits(q, 1e-9)) {
      path.message = "the straight joint path leaves the joint limits";
      return path;
    }
    if (auto hit = query.collides(q)) {
      path.blocking_object = *hit;
      path.message = "the straight joint-space path collides";
      return path;
    }
  }
  path.ok = true;
  path.waypoints = {start, goal};
  return path;
}

}  // namespace stap::sim
