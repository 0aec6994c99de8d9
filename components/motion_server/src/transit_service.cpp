#include "motion_server/transit_service.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "stap_core/errors.hpp"
#include "stap_core/geometry.hpp"
#include "stap_motion/collision_checker.hpp"

namespace motion_server {

namespace msg = stap::msg;
namespace motion = stap::motion;
using stap::InvalidArgumentError;

namespace {

void require_finite(double value, const std::string& field) {
  if (!std::isfinite(value)) throw InvalidArgumentError(field + " is not finite");
}

Eigen::Vector3d vector_from(const msg::Vector3& v, const std::string& field) {
  const Eigen::Vector3d out(v.x(), v.y(), v.z());
  if (!out.allFinite()) throw InvalidArgumentError(field + " is not finite");
  return out;
}

Eigen::Isometry3d pose_from(const msg::Pose& p, const std::string& field) {
  const Eigen::Vector3d position = vector_from(p.position(), field + ".position");
  const auto& q = p.orientation();
  const Eigen::Quaterniond orientation(q.w(), q.x(), q.y(), q.z());
  if (!orientation.coeffs().allFinite() || std::abs(orientation.norm() - 1.0) > 1e-3) {
    throw InvalidArgumentError(field + ".orientation must be a unit quaternion");
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = orientation.normalized().toRotationMatrix();
  t.translation() = position;
  return t;
}

motion::JointVector joints_from(const std::vector<double>& values, const std::string& field,
                                const motion::PandaModel& model) {
  if (values.size() != 7) {
    throw InvalidArgumentError(field + " has " + std::to_string(values.size()) + " values; the Panda has 7 joints");
  }
  motion::JointVector q;
  for (int j = 0; j < 7; ++j) {
    require_finite(values[j], field + "[" + std::to_string(j) + "]");
    q[j] = values[j];
  }
  const auto& limits = model.limits();
  for (int j = 0; j < 7; ++j) {
    if (q[j] < limits.lower[j] - 1e-9 || q[j] > limits.upper[j] + 1e-9) {
      throw InvalidArgumentError(field + "[" + std::to_string(j) + "] = " + std::to_string(q[j]) +
                                 " is outside joint " + std::to_string(j + 1) + "'s limits [" +
                                 std::to_string(limits.lower[j]) + ", " + std::to_string(limits.upper[j]) + "]");
    }
  }
  return model.clamp_to_limits(q);
}

stap::SceneObject object_from(const msg::ObjectState& in, const std::string& field) {
  stap::SceneObject out;
  if (in.name().empty()) throw InvalidArgumentError(field + ".name is empty");
  out.name = in.name();
  const auto kind = stap::parse_object_kind(in.kind());
  if (!kind) throw InvalidArgumentError(field + ".kind '" + in.kind() + "' is not one of table, box, hook, rack");
  out.kind = *kind;
  out.state.pose.position = vector_from(in.position(), field + ".position");
  out.state.pose.orientation = stap::quaternion_from_axis_angle(vector_from(in.axis_angle(), field + ".axis_angle"));
  out.state.box_size = vector_from(in.box_size(), field + ".box_size");
  if ((out.state.box_size.array() < 0).any()) throw InvalidArgumentError(field + ".box_size is negative");
  if (out.kind == stap::ObjectKind::kBox && !(out.state.box_size.minCoeff() > 0)) {
    throw InvalidArgumentError(field + ".box_size must be positive for a box");
  }
  require_finite(in.head_length(), field + ".head_length");
  require_finite(in.handle_length(), field + ".handle_length");
  require_finite(in.handle_y(), field + ".handle_y");
  if (in.head_length() < 0 || in.handle_length() < 0) {
    throw InvalidArgumentError(field + ": hook lengths must not be negative");
  }
  out.state.head_length = in.head_length();
  out.state.handle_length = in.handle_length();
  out.state.handle_y = in.handle_y();
  return out;
}

msg::JointTrajectoryPoint point_to_message(const motion::TrajectoryPoint& p) {
  msg::JointTrajectoryPoint out;
  out.time_from_start_s(p.time);
  for (int j = 0; j < 7; ++j) {
    out.positions()[j] = p.position[j];
    out.velocities()[j] = p.velocity[j];
    out.accelerations()[j] = p.acceleration[j];
  }
  return out;
}

}  // namespace

msg::PlanTransitReply plan_transit(const msg::PlanTransitRequest& request, const MotionServerConfig& config,
                                   const motion::PandaModel& model) {
  // ---- validate and convert ----
  const motion::JointVector start = joints_from(request.start_joints(), "start_joints", model);
  const bool pose_goal = request.goal_kind() == msg::TRANSIT_GOAL_POSE;
  if (!pose_goal && request.goal_kind() != msg::TRANSIT_GOAL_JOINTS) {
    throw InvalidArgumentError("goal_kind must be TRANSIT_GOAL_JOINTS or TRANSIT_GOAL_POSE");
  }
  motion::JointVector goal = motion::JointVector::Zero();
  Eigen::Isometry3d goal_pose = Eigen::Isometry3d::Identity();
  if (pose_goal) {
    goal_pose = pose_from(request.goal_pose(), "goal_pose");
  } else {
    goal = joints_from(request.goal_joints(), "goal_joints", model);
  }

  const auto& objects_in = request.scene().objects();
  if (objects_in.size() > static_cast<std::size_t>(config.max_objects)) {
    throw InvalidArgumentError("scene.objects has " + std::to_string(objects_in.size()) + " objects; at most " +
                               std::to_string(config.max_objects) + " are accepted");
  }
  std::vector<stap::SceneObject> objects;
  std::set<std::string> names;
  for (std::size_t i = 0; i < objects_in.size(); ++i) {
    objects.push_back(object_from(objects_in[i], "scene.objects[" + std::to_string(i) + "]"));
    if (!names.insert(objects.back().name).second) {
      throw InvalidArgumentError("scene.objects: the name '" + objects.back().name + "' appears twice");
    }
  }
  std::optional<motion::AttachedObject> attached;
  if (!request.attached_object().empty()) {
    std::vector<stap::SceneObject> rest;
    for (stap::SceneObject& o : objects) {
      if (o.name == request.attached_object()) {
        attached = motion::AttachedObject{o, pose_from(request.attached_object_in_end_effector(),
                                                       "attached_object_in_end_effector")};
      } else {
        rest.push_back(std::move(o));
      }
    }
    if (!attached) {
      throw InvalidArgumentError("attached_object '" + request.attached_object() + "' is not in scene.objects");
    }
    if (attached->object.kind == stap::ObjectKind::kTable) throw InvalidArgumentError("the table cannot be attached");
    objects = std::move(rest);
  }

  const double opening = request.gripper_opening();
  require_finite(opening, "gripper_opening");
  if (opening < 0.0 || opening > 0.1) throw InvalidArgumentError("gripper_opening must be in [0, 0.1] m");
  motion::TransitPlannerConfig planner_config = config.planner;
  if (!request.planner().empty()) {
    const auto& known = motion::transit_planner_names();
    if (std::find(known.begin(), known.end(), request.planner()) == known.end()) {
      throw InvalidArgumentError("planner '" + request.planner() + "' is not one of RRTConnect, RRT, PRM, LBKPIECE1, BITstar");
    }
    planner_config.planner = request.planner();
  }
  const double time_limit = request.time_limit_s();
  require_finite(time_limit, "time_limit_s");
  if (time_limit < 0.0 || time_limit > config.max_time_limit) {
    throw InvalidArgumentError("time_limit_s must be in [0, " + std::to_string(config.max_time_limit) + "] s");
  }
  if (time_limit > 0.0) planner_config.time_limit = time_limit;
  const double margin = request.safety_margin();
  require_finite(margin, "safety_margin");
  if (margin < 0.0 || margin > 0.1) throw InvalidArgumentError("safety_margin must be in [0, 0.1] m");
  planner_config.seed = request.seed();
  const double period = request.sample_period_s();
  require_finite(period, "sample_period_s");
  if (period != 0.0 && (period < 1e-3 || period > 10.0)) {
    throw InvalidArgumentError("sample_period_s must be 0 or in [0.001, 10] s");
  }

  motion::CollisionCheckerOptions options;
  options.margin = margin > 0.0 ? margin : config.safety_margin;
  options.gripper_opening = opening > 0.0 ? opening : 0.085;
  motion::CollisionChecker checker(model, objects, options);
  if (attached) checker.attach(*attached);
  const motion::TransitPlanner planner(planner_config);

  // ---- plan ----
  const motion::TransitResult result =
      pose_goal ? planner.plan_to_pose(checker, start, goal_pose) : planner.plan(checker, start, goal);

  // ---- reply ----
  msg::PlanTransitReply reply;
  reply.outcome(motion::asString(result.status));
  reply.outcome_message(result.message);
  reply.straight_line(result.straight_line);
  reply.planner(result.planner);
  reply.planning_time_s(result.total_time);
  for (int j = 0; j < 7; ++j) reply.goal_joints()[j] = result.goal[j];
  if (result.ok()) {
    const motion::JointTrajectory& trajectory = result.trajectory;
    reply.duration_s(trajectory.duration());
    for (double t : trajectory.times()) reply.waypoints().push_back(point_to_message(trajectory.sample(t)));
    if (period > 0.0) {
      const double count = trajectory.duration() / period;
      if (count > config.max_samples) {
        throw InvalidArgumentError("sample_period_s = " + std::to_string(period) + " s gives " +
                                   std::to_string(static_cast<long>(count)) + " samples of the " +
                                   std::to_string(trajectory.duration()) + " s trajectory; at most " +
                                   std::to_string(config.max_samples));
      }
      for (const motion::TrajectoryPoint& p : trajectory.sample_uniform(period)) {
        reply.samples().push_back(point_to_message(p));
      }
    }
  }
  return reply;
}

}  // namespace motion_server
