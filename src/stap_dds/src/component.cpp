#include "stap_dds/component.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <ctime>
#include <iostream>
#include <stdexcept>

#include "stap_interfaces/yaml_codec.hpp"

namespace stap::dds {

namespace msg = stap::msg;

const char* to_string(LifecycleState state) {
  switch (state) {
    case msg::LIFECYCLE_UNCONFIGURED: return "unconfigured";
    case msg::LIFECYCLE_INACTIVE: return "inactive";
    case msg::LIFECYCLE_ACTIVE: return "active";
    case msg::LIFECYCLE_FINALIZED: return "finalized";
  }
  return "unknown";
}

const char* to_string(LifecycleTransition transition) {
  switch (transition) {
    case msg::TRANSITION_CONFIGURE: return "configure";
    case msg::TRANSITION_ACTIVATE: return "activate";
    case msg::TRANSITION_DEACTIVATE: return "deactivate";
    case msg::TRANSITION_CLEANUP: return "cleanup";
    case msg::TRANSITION_SHUTDOWN: return "shutdown";
  }
  return "unknown";
}

namespace {

std::string host_name() {
  char buffer[256] = {0};
  gethostname(buffer, sizeof(buffer) - 1);
  return buffer;
}

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

msg::Parameter to_message(const stap::config::FieldDescription& field) {
  msg::Parameter parameter;
  parameter.name(field.key);
  parameter.value_yaml(field.value);
  parameter.type(field.type);
  parameter.description(field.doc);
  parameter.constraint(field.constraint);
  return parameter;
}

}  // namespace

uint32_t restarts_from_environment() {
  const char* text = std::getenv("STAP_RESTARTS");
  if (text == nullptr || *text == '\0') return 0;
  char* end = nullptr;
  errno = 0;
  const unsigned long long value = std::strtoull(text, &end, 10);
  if (*end != '\0' || errno != 0 || text[0] == '-' || value > std::numeric_limits<uint32_t>::max()) {
    throw std::invalid_argument(std::string("STAP_RESTARTS must be a non-negative integer, not '") + text + "'");
  }
  return static_cast<uint32_t>(value);
}

Component::Component(std::string type, ComponentOptions options)
    : type_(std::move(type)), name_(options.name), options_(std::move(options)) {
  if (const std::string reason = validate_name(name_); !reason.empty()) {
    throw std::invalid_argument("component name: " + reason);
  }
  participant_ = options_.participant;
  if (!participant_) {
    ParticipantOptions participant_options = options_.participant_options;
    participant_options.name = name_;
    participant_ = std::make_shared<Participant>(participant_options);
  }

  status_publisher_ = std::make_unique<Publisher<msg::ComponentStatusPubSubType>>(
      participant_, component_status_topic(), QosPreset::kLatchedState);
  status_v2_publisher_ = std::make_unique<Publisher<msg::ComponentStatusV2PubSubType>>(
      participant_, component_status_v2_topic(), QosPreset::kLatchedState);

  get_state_service_ = std::make_unique<
      ServiceServer<msg::GetLifecycleStateRequestPubSubType, msg::GetLifecycleStateReplyPubSubType>>(
      participant_, name_ + "/get_state", [this](const msg::GetLifecycleStateRequest&) {
        msg::GetLifecycleStateReply reply;
        reply.state(state());
        return reply;
      });
  change_state_service_ = std::make_unique<
      ServiceServer<msg::ChangeLifecycleStateRequestPubSubType, msg::ChangeLifecycleStateReplyPubSubType>>(
      participant_, name_ + "/change_state", [this](const msg::ChangeLifecycleStateRequest& request) {
        const TransitionResult result = change_state(request.transition());
        msg::ChangeLifecycleStateReply reply;
        reply.state(state());
        if (!result.success) reply.status(make_status(msg::STATUS_FAILED_PRECONDITION, result.message));
        return reply;
      });
  get_parameters_service_ = std::make_unique<
      ServiceServer<msg::GetParametersRequestPubSubType, msg::GetParametersReplyPubSubType>>(
      participant_, name_ + "/get_parameters", [this](const msg::GetParametersRequest& request) {
        msg::GetParametersReply reply;
        const auto fields = describe_parameters();
        for (const auto& wanted : request.names()) {
          bool found = false;
          for (const auto& field : fields) found = found || field.key == wanted;
          if (!found) throw ServiceError(msg::STATUS_NOT_FOUND, "component '" + name_ + "' has no parameter '" + wanted + "'");
        }
        for (const auto& field : fields) {
          bool wanted = request.names().empty();
          for (const auto& name : request.names()) wanted = wanted || name == field.key;
          if (wanted) reply.parameters().push_back(to_message(field));
        }
        return reply;
      });
  set_parameters_service_ = std::make_unique<
      ServiceServer<msg::SetParametersRequestPubSubType, msg::SetParametersReplyPubSubType>>(
      participant_, name_ + "/set_parameters", [this](const msg::SetParametersRequest& request) {
        std::vector<std::pair<std::string, YAML::Node>> changes;
        for (const auto& parameter : request.parameters()) {
          YAML::Node value;
          try {
            value = YAML::Load(parameter.value_yaml());
          } catch (const YAML::Exception& e) {
            throw ServiceError(msg::STATUS_INVALID_ARGUMENT,
                               "'" + parameter.name() + "': value is not YAML: " + e.what());
          }
          changes.emplace_back(parameter.name(), value);
        }
        set_parameters(changes);  // ConfigError → INVALID_ARGUMENT naming the key
        msg::SetParametersReply reply;
        for (const auto& field : describe_parameters()) {
          for (const auto& parameter : request.parameters()) {
            if (parameter.name() == field.key) reply.parameters().push_back(to_message(field));
          }
        }
        return reply;
      });
  for (const char* service : {"get_state", "change_state", "get_parameters", "set_parameters"}) {
    register_service_name(name_ + "/" + service);
  }

  publish_status();
  heartbeat_ = std::thread([this] { heartbeat_loop(); });
}

Component::~Component() {
  {
    std::lock_guard<std::mutex> lock(heartbeat_mutex_);
    heartbeat_stop_ = true;
  }
  heartbeat_wake_.notify_all();
  if (heartbeat_.joinable()) heartbeat_.join();
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    state_ = msg::LIFECYCLE_FINALIZED;
    starting_ = false;
  }
  publish_status();
}

LifecycleState Component::state() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return state_;
}

bool Component::starting() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return starting_;
}

void Component::end_starting() {
  std::lock_guard<std::mutex> lock(state_mutex_);
  starting_ = false;
}

void Component::refuse_unless_active() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (state_ == msg::LIFECYCLE_ACTIVE) return;
  // Either answer describes this moment, not the request: a resend once active must run it (not cached).
  if (starting_) {
    std::string state = to_string(state_);
    if (running_ == msg::TRANSITION_CONFIGURE) state += ", configuring";
    if (running_ == msg::TRANSITION_ACTIVATE) state += ", activating";
    throw ServiceError(msg::STATUS_UNAVAILABLE,
                       "component '" + name_ + "' is starting (state: " + state + "); retry when it is active",
                       ReplyCaching::kNotCached);
  }
  throw ServiceError(msg::STATUS_FAILED_PRECONDITION,
                     "component '" + name_ + "' is not active (state: " + to_string(state_) + ")",
                     ReplyCaching::kNotCached);
}

void Component::set_state(LifecycleState state, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    state_ = state;
    status_message_ = message;
    if (state == msg::LIFECYCLE_ACTIVE) starting_ = false;
  }
  publish_status();
}

TransitionResult Component::change_state(LifecycleTransition transition) {
  std::lock_guard<std::mutex> lock(transition_mutex_);
  const LifecycleState before = state();
  {
    std::lock_guard<std::mutex> state_lock(state_mutex_);
    running_ = transition;
  }
  TransitionResult result;
  try {
    result = run_transition(transition);
  } catch (const std::exception& e) {
    result = TransitionResult::failure(e.what());
    end_starting();  // a callback threw: the component will not come up by itself
  }
  {
    std::lock_guard<std::mutex> state_lock(state_mutex_);
    running_.reset();
  }
  if (result.success) {
    log(std::string(to_string(transition)) + ": " + to_string(before) + " -> " + to_string(state()));
  } else {
    log(std::string(to_string(transition)) + " failed: " + result.message);
  }
  return result;
}

TransitionResult Component::run_transition(LifecycleTransition transition) {
  const LifecycleState current = state();
  auto invalid = [&] {
    return TransitionResult::failure(std::string("cannot ") + to_string(transition) + " component '" + name_ +
                                     "' while it is " + to_string(current));
  };
  switch (transition) {
    // Starting (see starting()) ends with a failed configure or activate and with a cleanup or shutdown that is
    // not refused as invalid; set_state ends it at the first activation.
    case msg::TRANSITION_CONFIGURE: {
      if (current != msg::LIFECYCLE_UNCONFIGURED) return invalid();
      TransitionResult result = on_configure();
      if (result.success) {
        set_state(msg::LIFECYCLE_INACTIVE, "");
      } else {
        end_starting();
      }
      return result;
    }
    case msg::TRANSITION_ACTIVATE: {
      if (current != msg::LIFECYCLE_INACTIVE) return invalid();
      TransitionResult result = on_activate();
      if (result.success) {
        set_state(msg::LIFECYCLE_ACTIVE, "");
      } else {
        end_starting();
      }
      return result;
    }
    case msg::TRANSITION_DEACTIVATE: {
      if (current != msg::LIFECYCLE_ACTIVE) return invalid();  // so starting has ended already
      TransitionResult result = on_deactivate();
      if (result.success) set_state(msg::LIFECYCLE_INACTIVE, "");
      return result;
    }
    case msg::TRANSITION_CLEANUP: {
      if (current != msg::LIFECYCLE_INACTIVE) return invalid();
      end_starting();
      TransitionResult result = on_cleanup();
      if (result.success) set_state(msg::LIFECYCLE_UNCONFIGURED, "");
      return result;
    }
    case msg::TRANSITION_SHUTDOWN: {
      if (current == msg::LIFECYCLE_FINALIZED) return invalid();
      end_starting();
      if (current == msg::LIFECYCLE_ACTIVE) on_deactivate();
      on_shutdown();
      set_state(msg::LIFECYCLE_FINALIZED, "");
      return TransitionResult::ok();
    }
  }
  return TransitionResult::failure("unknown transition");
}

void Component::bring_up() {
  for (auto transition : {msg::TRANSITION_CONFIGURE, msg::TRANSITION_ACTIVATE}) {
    const TransitionResult result = change_state(transition);
    if (!result.success) {
      throw std::runtime_error("component '" + name_ + "': " + to_string(transition) + " failed: " + result.message);
    }
  }
}

void Component::shut_down() {
  if (state() != msg::LIFECYCLE_FINALIZED) change_state(msg::TRANSITION_SHUTDOWN);
}

std::vector<stap::config::FieldDescription> Component::describe_parameters() const {
  if (!parameters_.bound()) return {};
  return parameters_.describe();
}

void Component::set_parameters(const std::vector<std::pair<std::string, YAML::Node>>& changes) {
  if (!parameters_.bound()) {
    throw stap::ConfigError(changes.empty() ? "" : changes.front().first,
                            "component '" + name_ + "' has no parameters");
  }
  parameters_.set(changes);
  std::string keys;
  for (const auto& change : changes) keys += (keys.empty() ? "" : ", ") + change.first;
  log("parameters set: " + keys);
}

void Component::apply_parameter_file() {
  if (options_.parameter_file.empty()) return;
  const YAML::Node values = read_parameter_file(options_.parameter_file, name_);
  if (!values || values.IsNull()) return;
  try {
    parameters_.load(values);
  } catch (const stap::ConfigError& e) {
    throw stap::ConfigError(e.key(), options_.parameter_file + " (component '" + name_ + "'): " + e.what());
  }
}

void Component::register_service_name(const std::string& service) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  services_.push_back(service);
}

void Component::publish_status() {
  msg::ComponentStatus status;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    status.state(state_);
    status.message(status_message_);
    status.services(services_);
  }
  status.name(name_);
  status.type(type_);
  static const std::string host = host_name();
  status.host(host);
  status.pid(static_cast<int32_t>(getpid()));
  status.stamp_ns(now_ns());
  status.uptime_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count());
  status.requests_served(requests_served_.load());
  if (status_publisher_) status_publisher_->publish(status);
  msg::ComponentStatusV2 v2;
  v2.name(status.name());
  v2.type(status.type());
  v2.state(status.state());
  v2.host(status.host());
  v2.pid(status.pid());
  v2.stamp_ns(status.stamp_ns());
  v2.uptime_s(status.uptime_s());
  v2.requests_served(status.requests_served());
  v2.services(status.services());
  v2.message(status.message());
  v2.restarts(restarts_);
  if (status_v2_publisher_) status_v2_publisher_->publish(v2);
}

void Component::heartbeat_loop() {
  std::unique_lock<std::mutex> lock(heartbeat_mutex_);
  while (!heartbeat_wake_.wait_for(lock, std::chrono::seconds(1), [&] { return heartbeat_stop_; })) {
    lock.unlock();
    publish_status();
    lock.lock();
  }
}

void Component::log(const std::string& message) const {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  std::tm local{};
  localtime_r(&seconds, &local);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%H:%M:%S", &local);
  std::fprintf(stderr, "[%s] [%s] %s\n", stamp, name_.c_str(), message.c_str());
}

}  // namespace stap::dds
