#include "robot_contract/scripted_robot.hpp"

#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/component_registry.hpp"
#include "stap_dds/service_status.hpp"

namespace robot_contract {

namespace msg = stap::msg;
using stap::dds::ServiceError;
using stap::sim::FailureReason;
using stap::sim::Skill;

std::optional<FailureReason> parse_outcome(const std::string& name) {
  if (name == "success") return FailureReason::kNone;
  for (int r = static_cast<int>(FailureReason::kNotHolding); r <= static_cast<int>(FailureReason::kPhysicsError); ++r) {
    if (name == stap::sim::to_string(static_cast<FailureReason>(r))) return static_cast<FailureReason>(r);
  }
  return std::nullopt;
}

void check_call(const stap::sim::PrimitiveCall& call, const stap::WorldSnapshot& world) {
  const std::optional<Skill> skill = stap::sim::parse_skill(call.skill);
  if (!skill) throw stap::InvalidArgumentError("unknown skill '" + call.skill + "' (expected pick, place, pull or push)");
  const std::string what = stap::sim::to_string(*skill);
  const int n = static_cast<int>(call.arguments.size());
  if (n < stap::sim::min_arguments(*skill) || n > stap::sim::max_arguments(*skill)) {
    throw stap::InvalidArgumentError(what + " takes 2" + (*skill == Skill::kPush ? " or 3" : "") +
                                     " arguments, got " + std::to_string(n));
  }
  std::vector<stap::ObjectKind> kinds;
  for (int i = 0; i < n; ++i) {
    const std::string& name = call.arguments[i];
    const stap::SceneObject* found = nullptr;
    for (const stap::SceneObject& o : world.objects) found = o.name == name ? &o : found;
    if (!found) throw stap::NotFoundError(what + ": no object called '" + name + "'");
    for (int j = 0; j < i; ++j) {
      if (call.arguments[j] == name) throw stap::InvalidArgumentError(what + ": '" + name + "' is passed twice");
    }
    kinds.push_back(found->kind);
  }
  const bool moves_target = *skill == Skill::kPull || *skill == Skill::kPush;
  if (!moves_target && kinds[0] == stap::ObjectKind::kTable) {
    throw stap::InvalidArgumentError(what + ": the table cannot be picked or placed");
  }
  if (moves_target) {
    if (kinds[0] == stap::ObjectKind::kTable || kinds[0] == stap::ObjectKind::kHook) {
      throw stap::InvalidArgumentError(what + ": the target must be a movable object");
    }
    if (kinds[1] != stap::ObjectKind::kHook) {
      throw stap::InvalidArgumentError(what + ": the second argument must be a hook, '" + call.arguments[1] +
                                       "' is not");
    }
    if (n == 3 && kinds[2] != stap::ObjectKind::kRack) {
      throw stap::InvalidArgumentError(what + ": the third argument must be a rack");
    }
  }
}

ScriptedRobotServer::ScriptedRobotServer(stap::dds::ComponentOptions options)
    : stap::dds::Component("robot_contract::ScriptedRobotServer", std::move(options)) {
  const auto check = [](const ScriptedRobotConfig& c) {
    for (const std::string& outcome : c.outcomes) {
      if (!parse_outcome(outcome)) return "outcomes: '" + outcome + "' is neither success nor a failure reason";
    }
    return std::string();
  };
  declare_parameters(&config_, stap::dds::ParameterSet::Validator<ScriptedRobotConfig>(check));
}

ScriptedRobotServer::~ScriptedRobotServer() { shut_down(); }

stap::dds::TransitionResult ScriptedRobotServer::on_configure() {
  world_.reset();
  latest_ = {};
  executed_ = 0;
  world_publisher_ = std::make_unique<stap::dds::Publisher<msg::WorldSnapshotPubSubType>>(
      participant(), stap::dds::topic_name(name() + "/world_state"), stap::dds::QosPreset::kLatchedState);
  stap::dds::ServiceOptions exclusive;
  exclusive.reject_while_busy = true;
  get_service_ = create_service<msg::GetStateRequestPubSubType, msg::GetStateReplyPubSubType>(
      name() + "/get_world_state", [this](const msg::GetStateRequest& r) { return get_state(r); });
  set_service_ = create_service<msg::SetStateRequestPubSubType, msg::SetStateReplyPubSubType>(
      name() + "/set_world_state", [this](const msg::SetStateRequest& r) { return set_state(r); }, exclusive);
  execute_service_ = create_service<msg::ExecutePrimitiveRequestPubSubType, msg::ExecutePrimitiveReplyPubSubType>(
      name() + "/execute_primitive", [this](const msg::ExecutePrimitiveRequest& r) { return execute(r); }, exclusive);
  return stap::dds::TransitionResult::ok();
}

stap::dds::TransitionResult ScriptedRobotServer::on_cleanup() {
  execute_service_.reset();
  set_service_.reset();
  get_service_.reset();
  world_publisher_.reset();
  return stap::dds::TransitionResult::ok();
}

msg::WorldSnapshot ScriptedRobotServer::publish(const stap::WorldSnapshot& snapshot) {
  msg::WorldSnapshot message = sim_server::to_message(snapshot);
  message.state().sequence_number(latest_.state().sequence_number() + 1);
  latest_ = message;
  world_publisher_->publish(message);
  return message;
}

msg::GetStateReply ScriptedRobotServer::get_state(const msg::GetStateRequest&) {
  std::lock_guard<std::mutex> lock(world_mutex_);
  if (!world_) throw ServiceError(msg::STATUS_FAILED_PRECONDITION, "no world yet: call set_world_state first");
  msg::GetStateReply reply;
  reply.snapshot(latest_);
  return reply;
}

msg::SetStateReply ScriptedRobotServer::set_state(const msg::SetStateRequest& request) {
  stap::WorldSnapshot snapshot = sim_server::from_message(request.snapshot());  // validates every field
  if (request.observation_only()) {
    snapshot.arm_joints = stap::kHomeArmJoints;
    snapshot.held_object.clear();
    snapshot.grasp_transform = stap::Pose{};
  }
  std::lock_guard<std::mutex> lock(world_mutex_);
  world_ = snapshot;
  msg::SetStateReply reply;
  reply.snapshot(publish(*world_));
  return reply;
}

FailureReason ScriptedRobotServer::next_outcome() {
  const ScriptedRobotConfig config = parameters_copy(config_);
  if (config.outcomes.empty()) return FailureReason::kNone;
  return *parse_outcome(config.outcomes[executed_++ % config.outcomes.size()]);
}

msg::ExecutePrimitiveReply ScriptedRobotServer::execute(const msg::ExecutePrimitiveRequest& request) {
  const stap::sim::PrimitiveCall call = sim_server::from_message(request.call());
  std::lock_guard<std::mutex> lock(world_mutex_);
  if (!world_) throw ServiceError(msg::STATUS_FAILED_PRECONDITION, "no world yet: call set_world_state first");
  check_call(call, *world_);
  const Skill skill = *stap::sim::parse_skill(call.skill);
  const std::string& held = world_->held_object;
  FailureReason failure = FailureReason::kNone;
  std::string message;
  // The hand checks come first, as in the simulator; then the script decides.
  if (skill == Skill::kPick && !held.empty()) {
    failure = FailureReason::kAlreadyHolding;
    message = "pick " + call.arguments[0] + ": already holding " + held;
  } else if (skill != Skill::kPick && held != call.arguments[skill == Skill::kPlace ? 0 : 1]) {
    failure = FailureReason::kNotHolding;
    message = call.skill + ": " + call.arguments[skill == Skill::kPlace ? 0 : 1] + " is not in hand (" +
              (held.empty() ? std::string("hand empty") : "holding " + held) + ")";
  } else {
    failure = next_outcome();
    if (failure != FailureReason::kNone) {
      message = std::string("scripted outcome of ") + call.skill + " " + call.arguments[0] + ": " +
                stap::sim::to_string(failure);
    }
  }
  if (failure == FailureReason::kNone) {
    if (skill == Skill::kPick) world_->held_object = call.arguments[0];
    if (skill == Skill::kPlace) world_->held_object.clear();
  }
  msg::ExecutePrimitiveReply reply;
  reply.reward(failure == FailureReason::kNone ? 1.0 : 0.0);
  reply.failure_reason(failure == FailureReason::kNone ? "" : stap::sim::to_string(failure));
  reply.failure_message(message);
  reply.snapshot(publish(*world_));
  return reply;
}

}  // namespace robot_contract

STAP_REGISTER_COMPONENT(robot_contract::ScriptedRobotServer, "robot_contract::ScriptedRobotServer", "robot")
