#include "sim_server/conversions.hpp"

#include <chrono>
#include <cmath>
#include <set>

#include "stap_core/errors.hpp"
#include "stap_core/geometry.hpp"

namespace sim_server {

namespace msg = stap::msg;

namespace {

msg::Vector3 to_message(const Eigen::Vector3d& v) {
  msg::Vector3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}

Eigen::Vector3d from_message(const msg::Vector3& v, const std::string& field) {
  const Eigen::Vector3d out(v.x(), v.y(), v.z());
  if (!out.allFinite()) throw stap::InvalidArgumentError(field + " is not finite");
  return out;
}

void require_finite(double value, const std::string& field) {
  if (!std::isfinite(value)) throw stap::InvalidArgumentError(field + " is not finite");
}

stap::SceneObject object_from_message(const msg::ObjectState& in, const std::string& field) {
  stap::SceneObject out;
  if (in.name().empty()) throw stap::InvalidArgumentError(field + ".name is empty");
  out.name = in.name();
  const auto kind = stap::parse_object_kind(in.kind());
  if (!kind) {
    throw stap::InvalidArgumentError(field + ".kind '" + in.kind() + "' is not one of table, box, hook, rack");
  }
  out.kind = *kind;
  out.state.pose.position = from_message(in.position(), field + ".position");
  out.state.pose.orientation = stap::quaternion_from_axis_angle(from_message(in.axis_angle(), field + ".axis_angle"));
  out.state.box_size = from_message(in.box_size(), field + ".box_size");
  if ((out.state.box_size.array() < 0).any()) throw stap::InvalidArgumentError(field + ".box_size is negative");
  require_finite(in.head_length(), field + ".head_length");
  require_finite(in.handle_length(), field + ".handle_length");
  require_finite(in.handle_y(), field + ".handle_y");
  out.state.head_length = in.head_length();
  out.state.handle_length = in.handle_length();
  out.state.handle_y = in.handle_y();
  return out;
}

}  // namespace

msg::ObjectState to_message(const stap::SceneObject& object) {
  msg::ObjectState out;
  out.name(object.name);
  out.kind(stap::to_string(object.kind));
  out.position(to_message(object.state.pose.position));
  out.axis_angle(to_message(stap::axis_angle_from_quaternion(object.state.pose.orientation)));
  out.box_size(to_message(object.state.box_size));
  out.head_length(object.state.head_length);
  out.handle_length(object.state.handle_length);
  out.handle_y(object.state.handle_y);
  return out;
}

msg::WorldState to_world_state(const stap::WorldSnapshot& snapshot) {
  msg::WorldState out;
  out.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::system_clock::now().time_since_epoch()).count());
  msg::ObjectState end_effector;
  end_effector.kind("end_effector");
  end_effector.position(to_message(snapshot.end_effector.position));
  end_effector.axis_angle(to_message(stap::axis_angle_from_quaternion(snapshot.end_effector.orientation)));
  out.end_effector(end_effector);
  for (const auto& object : snapshot.objects) out.objects().push_back(to_message(object));
  return out;
}

msg::WorldSnapshot to_message(const stap::WorldSnapshot& snapshot) {
  msg::WorldSnapshot out;
  out.state(to_world_state(snapshot));
  for (int i = 0; i < 7; ++i) out.arm_joints()[i] = snapshot.arm_joints[i];
  out.gripper_opening(snapshot.gripper_opening);
  out.held_object(snapshot.held_object);
  out.grasp_transform().position(to_message(snapshot.grasp_transform.position));
  const auto& q = snapshot.grasp_transform.orientation;
  out.grasp_transform().orientation().x(q.x());
  out.grasp_transform().orientation().y(q.y());
  out.grasp_transform().orientation().z(q.z());
  out.grasp_transform().orientation().w(q.w());
  return out;
}

std::vector<stap::SceneObject> objects_from_message(const msg::WorldState& state) {
  if (state.objects().size() > static_cast<std::size_t>(stap::kMaxObjects - 1)) {
    throw stap::InvalidArgumentError("state.objects has " + std::to_string(state.objects().size()) +
                                     " objects; at most " + std::to_string(stap::kMaxObjects - 1) + " fit");
  }
  std::vector<stap::SceneObject> objects;
  std::set<std::string> names;
  for (std::size_t i = 0; i < state.objects().size(); ++i) {
    objects.push_back(object_from_message(state.objects()[i], "state.objects[" + std::to_string(i) + "]"));
    if (!names.insert(objects.back().name).second) {
      throw stap::InvalidArgumentError("state.objects: the name '" + objects.back().name + "' appears twice");
    }
  }
  return objects;
}

stap::WorldSnapshot from_message(const msg::WorldSnapshot& in) {
  stap::WorldSnapshot out;
  out.objects = objects_from_message(in.state());
  out.end_effector.position = from_message(in.state().end_effector().position(), "state.end_effector.position");
  out.end_effector.orientation =
      stap::quaternion_from_axis_angle(from_message(in.state().end_effector().axis_angle(), "state.end_effector.axis_angle"));
  for (int i = 0; i < 7; ++i) {
    require_finite(in.arm_joints()[i], "arm_joints[" + std::to_string(i) + "]");
    out.arm_joints[i] = in.arm_joints()[i];
  }
  require_finite(in.gripper_opening(), "gripper_opening");
  if (in.gripper_opening() < 0 || in.gripper_opening() > 0.1) {
    throw stap::InvalidArgumentError("gripper_opening must be in [0, 0.1] m");
  }
  out.gripper_opening = in.gripper_opening();
  out.held_object = in.held_object();
  if (!out.held_object.empty() && !out.find_object(out.held_object)) {
    throw stap::InvalidArgumentError("held_object '" + out.held_object + "' is not in state.objects");
  }
  out.grasp_transform.position = from_message(in.grasp_transform().position(), "grasp_transform.position");
  const auto& q = in.grasp_transform().orientation();
  const Eigen::Quaterniond orientation(q.w(), q.x(), q.y(), q.z());
  if (!orientation.coeffs().allFinite() || std::abs(orientation.norm() - 1.0) > 1e-3) {
    throw stap::InvalidArgumentError("grasp_transform.orientation must be a unit quaternion");
  }
  out.grasp_transform.orientation = orientation.normalized();
  return out;
}

stap::sim::PrimitiveCall from_message(const msg::SkillCall& in) {
  if (in.skill().empty()) throw stap::InvalidArgumentError("call.skill is empty");
  if (in.arguments().size() > 3) {
    throw stap::InvalidArgumentError("call.arguments has " + std::to_string(in.arguments().size()) +
                                     " names; no skill takes more than 3");
  }
  stap::sim::PrimitiveCall out;
  out.skill = in.skill();
  for (std::size_t i = 0; i < in.arguments().size(); ++i) {
    if (in.arguments()[i].empty()) throw stap::InvalidArgumentError("call.arguments[" + std::to_string(i) + "] is empty");
    out.arguments.push_back(in.arguments()[i]);
  }
  for (int i = 0; i < 4; ++i) {
    const double value = in.action()[i];
    if (!std::isfinite(value) || value < -1.0 || value > 1.0) {
      throw stap::InvalidArgumentError("call.action[" + std::to_string(i) + "] = " + std::to_string(value) +
                                       " must be a finite number in [-1, 1]");
    }
    out.action[i] = value;
  }
  return out;
}

}  // namespace sim_server
