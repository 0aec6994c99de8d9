#include "sim_server/sim_server.hpp"

#include "sim_server/conversions.hpp"
#include "stap_dds/component_registry.hpp"
#include "stap_dds/service_status.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"

namespace sim_server {

namespace msg = stap::msg;
using stap::dds::ServiceError;

SimServer::SimServer(stap::dds::ComponentOptions options)
    : stap::dds::Component("sim_server::SimServer", std::move(options)) {
  declare_parameters(&config_, stap::dds::ParameterSet::Validator<SimServerConfig>([](const SimServerConfig& c) {
    try {
      c.simulation.validate();
    } catch (const std::exception& e) {
      return std::string("simulation: ") + e.what();
    }
    return std::string();
  }));
}

SimServer::~SimServer() { shut_down(); }

stap::dds::TransitionResult SimServer::on_configure() {
  const SimServerConfig config = parameters_copy(config_);
  simulator_ = std::make_unique<stap::sim::Simulator>(config.simulation);
  has_world_ = false;
  world_publisher_ = std::make_unique<stap::dds::Publisher<msg::WorldSnapshotPubSubType>>(
      participant(), stap::dds::topic_name(name() + "/world_state"), stap::dds::QosPreset::kLatchedState);
  // Mutating calls reject rather than queue: the world runs one primitive at a time.
  stap::dds::ServiceOptions exclusive;
  exclusive.reject_while_busy = true;
  reset_service_ = create_service<msg::ResetRequestPubSubType, msg::ResetReplyPubSubType>(
      name() + "/reset", [this](const msg::ResetRequest& r) { return reset(r); }, exclusive);
  get_service_ = create_service<msg::GetStateRequestPubSubType, msg::GetStateReplyPubSubType>(
      name() + "/get_world_state", [this](const msg::GetStateRequest& r) { return get_state(r); });
  set_service_ = create_service<msg::SetStateRequestPubSubType, msg::SetStateReplyPubSubType>(
      name() + "/set_world_state", [this](const msg::SetStateRequest& r) { return set_state(r); }, exclusive);
  execute_service_ = create_service<msg::ExecutePrimitiveRequestPubSubType, msg::ExecutePrimitiveReplyPubSubType>(
      name() + "/execute_primitive", [this](const msg::ExecutePrimitiveRequest& r) { return execute(r); }, exclusive);
  return stap::dds::TransitionResult::ok();
}

stap::dds::TransitionResult SimServer::on_cleanup() {
  execute_service_.reset();
  set_service_.reset();
  get_service_.reset();
  reset_service_.reset();
  world_publisher_.reset();
  simulator_.reset();
  return stap::dds::TransitionResult::ok();
}

std::unique_lock<std::mutex> SimServer::lock_world(const char* what) {
  std::unique_lock<std::mutex> lock(world_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) {
    throw ServiceError(msg::STATUS_FAILED_PRECONDITION,
                       std::string("'") + name() + "' is busy with another call; " + what + " was not run");
  }
  return lock;
}

msg::WorldSnapshot SimServer::publish(const stap::WorldSnapshot& snapshot) {
  msg::WorldSnapshot message = to_message(snapshot);
  {
    std::lock_guard<std::mutex> lock(latest_mutex_);
    message.state().sequence_number(latest_.state().sequence_number() + 1);
    latest_ = message;
  }
  world_publisher_->publish(message);
  return message;
}

msg::ResetReply SimServer::reset(const msg::ResetRequest& request) {
  if (request.task().empty() == request.task_yaml().empty()) {
    throw ServiceError(msg::STATUS_INVALID_ARGUMENT, "give exactly one of task (a name) and task_yaml");
  }
  auto lock = lock_world("reset");
  const SimServerConfig config = parameters_copy(config_);
  const stap::sim::TaskSpec task = request.task().empty()
                                       ? stap::sim::parse_task_spec(request.task_yaml(), "task_yaml")
                                       : stap::sim::load_task(request.task(), config.tasks_dir);
  // The generator settles scenes in its own simulator, so a task that cannot be generated leaves the world
  // as it was.
  stap::sim::GeneratedScene scene;
  try {
    stap::sim::SceneGenerator generator(task, {}, config.simulation);
    scene = generator.generate(request.seed());
  } catch (const stap::sim::SceneGenerationError& e) {
    throw ServiceError(msg::STATUS_INVALID_ARGUMENT, e.what());
  }
  simulator_->restore(scene.snapshot);
  simulator_->set_seed(request.seed());
  has_world_ = true;
  msg::ResetReply reply;
  reply.snapshot(publish(simulator_->snapshot()));
  log("reset: task '" + task.name + "' seed " + std::to_string(request.seed()));
  return reply;
}

msg::GetStateReply SimServer::get_state(const msg::GetStateRequest&) {
  msg::GetStateReply reply;
  std::lock_guard<std::mutex> lock(latest_mutex_);
  if (latest_.state().sequence_number() == 0) {
    throw ServiceError(msg::STATUS_FAILED_PRECONDITION, "no world yet: call reset or set_world_state first");
  }
  reply.snapshot(latest_);
  return reply;
}

msg::SetStateReply SimServer::set_state(const msg::SetStateRequest& request) {
  // Validate the whole message before touching the world.
  stap::WorldSnapshot snapshot = from_message(request.snapshot());
  auto lock = lock_world("set_world_state");
  const bool had_world = has_world_;
  const stap::WorldSnapshot before = had_world ? simulator_->snapshot() : stap::WorldSnapshot{};
  try {
    if (request.observation_only()) {
      simulator_->restore(snapshot.observation(), snapshot.objects);
    } else {
      simulator_->restore(snapshot);
    }
  } catch (...) {
    if (had_world) simulator_->restore(before);
    throw;
  }
  has_world_ = true;
  msg::SetStateReply reply;
  reply.snapshot(publish(simulator_->snapshot()));
  return reply;
}

msg::ExecutePrimitiveReply SimServer::execute(const msg::ExecutePrimitiveRequest& request) {
  const stap::sim::PrimitiveCall call = from_message(request.call());
  auto lock = lock_world("execute_primitive");
  if (!has_world_) {
    throw ServiceError(msg::STATUS_FAILED_PRECONDITION, "no world yet: call reset or set_world_state first");
  }
  const stap::WorldSnapshot before = simulator_->snapshot();
  stap::sim::PrimitiveResult result;
  try {
    result = simulator_->execute(call);
  } catch (...) {
    simulator_->restore(before);  // a rejected call leaves the world as it was
    throw;
  }
  msg::ExecutePrimitiveReply reply;
  reply.reward(result.reward);
  reply.failure_reason(result.success() ? "" : stap::sim::to_string(result.failure));
  reply.failure_message(result.message);
  reply.truncated(result.truncated);
  reply.simulated_time_s(result.simulated_time);
  reply.wall_time_s(result.wall_time);
  reply.snapshot(publish(simulator_->snapshot()));
  return reply;
}

}  // namespace sim_server

STAP_REGISTER_COMPONENT(sim_server::SimServer, "sim_server::SimServer", "sim")
