#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "stap_dds/parameters.hpp"
#include "stap_dds/participant.hpp"
#include "stap_dds/publisher.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/service_server.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_interfaces/msg/ComponentPubSubTypes.h"

namespace stap::dds {

using LifecycleState = stap::msg::LifecycleState;
using LifecycleTransition = stap::msg::LifecycleTransition;

/// How a component is started: the same options whether it runs alone or composed in a container.
struct ComponentOptions {
  /// Unique in the graph; names its services ("<name>/get_state") and its parameter file section.
  std::string name;
  /// YAML parameter file (see read_parameter_file); empty: defaults only.
  std::string parameter_file;
  /// Participant settings, used when `participant` is null.
  ParticipantOptions participant_options;
  /// A participant shared by the components of one process (set by the container).
  std::shared_ptr<Participant> participant;
};

/// What a lifecycle callback reports. A failure keeps the previous state and its message is returned to the
/// caller of change_state.
struct TransitionResult {
  bool success = true;
  std::string message;
  static TransitionResult ok() { return {}; }
  static TransitionResult failure(std::string why) { return {false, std::move(why)}; }
};

const char* to_string(LifecycleState state);
const char* to_string(LifecycleTransition transition);

/// How many times a supervisor restarted this process: STAP_RESTARTS (set by launch_scripts/supervise.sh), 0
/// when unset. @throws std::invalid_argument when it is not a non-negative integer.
uint32_t restarts_from_environment();

/// The base of every STAP component: a DDS participant (own or shared), a lifecycle
/// (unconfigured → inactive → active → finalized) with get_state/change_state services, parameters from a
/// YAML file with get_parameters/set_parameters services, and a latched ComponentStatus heartbeat on
/// rt/stap/component_status (and ComponentStatusV2, with the supervisor's restart count, on
/// rt/stap/component_status_v2).
///
/// Derived classes declare their parameters in the constructor, create their DDS entities in on_configure or
/// on_activate, and use `create_service` for services that only answer while the component is active.
class Component {
 public:
  /// @throws DdsError when DDS entities cannot be created, std::invalid_argument for a bad name.
  Component(std::string type, ComponentOptions options);
  virtual ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::string& name() const { return name_; }
  const std::string& type() const { return type_; }
  LifecycleState state() const;
  /// Whether the component is on its way up: from its construction until it first becomes active, while it is
  /// UNCONFIGURED or INACTIVE, including while on_configure or on_activate runs (a process just started or
  /// restarted by a supervisor, or started with --no-activate and not yet brought up). Starting ends for good
  /// at the first activation, at a cleanup or shutdown (deliberate, even before any activation), and when
  /// on_configure or on_activate fails (the component will not come up by itself); a refused transition
  /// (activate while unconfigured) changes nothing. A component that was active once is never starting again,
  /// even configured anew after a deactivate and cleanup.
  bool starting() const;
  std::shared_ptr<Participant> participant() const { return participant_; }

  /// Runs one lifecycle transition. Invalid transitions (e.g. activate while unconfigured) fail with a message.
  TransitionResult change_state(LifecycleTransition transition);
  /// configure then activate; @throws std::runtime_error with the failing transition's message.
  void bring_up();
  /// Deactivates if active, then shuts down (idempotent). Call before destruction of a derived class.
  void shut_down();

  /// Everything the get_parameters service reports.
  std::vector<stap::config::FieldDescription> describe_parameters() const;
  /// Sets parameters as set_parameters does. @throws stap::ConfigError naming the bad key.
  void set_parameters(const std::vector<std::pair<std::string, YAML::Node>>& changes);

 protected:
  virtual TransitionResult on_configure() { return TransitionResult::ok(); }
  virtual TransitionResult on_activate() { return TransitionResult::ok(); }
  virtual TransitionResult on_deactivate() { return TransitionResult::ok(); }
  virtual TransitionResult on_cleanup() { return TransitionResult::ok(); }
  virtual void on_shutdown() {}

  /// Binds the component's parameter struct: applies the parameter file's values now and serves them.
  /// @throws stap::ConfigError (with the file name) for a bad key or value in the file.
  template <class Config>
  void declare_parameters(Config* config, ParameterSet::Validator<Config> validator = {}) {
    parameters_ = ParameterSet::bind(config, &parameter_mutex_, std::move(validator));
    apply_parameter_file();
  }

  /// A copy of the parameters, consistent even while a set_parameters call runs.
  template <class Config>
  Config parameters_copy(const Config& config) const {
    std::lock_guard<std::mutex> lock(parameter_mutex_);
    return config;
  }

  /// A service whose handler runs only while the component is active. Otherwise the request is refused without
  /// running it, and the refusal is not kept in the server's reply cache, so a resend of the same header once
  /// the component is active is executed (ReplyCaching::kNotCached):
  ///  - while starting() (see there): STATUS_UNAVAILABLE "component 'NAME' is starting (state: unconfigured,
  ///    configuring); retry when it is active" — retryable, like a full queue or a lost server;
  ///  - otherwise (deactivated, cleaned up, finalized, or a failed configure/activate): STATUS_FAILED_PRECONDITION
  ///    "component 'NAME' is not active (state: inactive)" — the component was taken out of service.
  /// The decision is refuse_unless_active (component.cpp).
  /// An intake (ServiceServer::Intake) sees only requests that arrive while the component is active; the
  /// others go to the queue untouched, to be refused there.
  template <class RequestPubSubType, class ReplyPubSubType>
  std::unique_ptr<ServiceServer<RequestPubSubType, ReplyPubSubType>> create_service(
      const std::string& service,
      typename ServiceServer<RequestPubSubType, ReplyPubSubType>::Handler handler, ServiceOptions options = {},
      typename ServiceServer<RequestPubSubType, ReplyPubSubType>::Intake intake = {}) {
    using Request = typename RequestPubSubType::type;
    using Reply = typename ReplyPubSubType::type;
    register_service_name(service);
    auto guarded = [this, handler = std::move(handler)](const Request& request) -> Reply {
      refuse_unless_active();
      ++requests_served_;
      return handler(request);
    };
    typename ServiceServer<RequestPubSubType, ReplyPubSubType>::Intake guarded_intake;
    if (intake) {
      guarded_intake = [this, intake = std::move(intake)](const Request& request) -> std::optional<Reply> {
        if (state() != stap::msg::LIFECYCLE_ACTIVE) return std::nullopt;
        return intake(request);
      };
    }
    return std::make_unique<ServiceServer<RequestPubSubType, ReplyPubSubType>>(
        participant_, service, std::move(guarded), options, std::move(guarded_intake));
  }

  void log(const std::string& message) const;

 private:
  void apply_parameter_file();
  /// Returns while active; otherwise throws the ServiceError create_service documents.
  void refuse_unless_active() const;
  void end_starting();
  void register_service_name(const std::string& service);
  void publish_status();
  void heartbeat_loop();
  void set_state(LifecycleState state, const std::string& message);
  TransitionResult run_transition(LifecycleTransition transition);

  std::string type_;
  std::string name_;
  ComponentOptions options_;
  std::shared_ptr<Participant> participant_;
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();

  mutable std::mutex state_mutex_;
  std::mutex transition_mutex_;
  LifecycleState state_ = stap::msg::LIFECYCLE_UNCONFIGURED;
  bool starting_ = true;                        // see starting()
  std::optional<LifecycleTransition> running_;  // the transition change_state runs now
  std::string status_message_;
  std::vector<std::string> services_;
  std::atomic<uint64_t> requests_served_{0};

  mutable std::mutex parameter_mutex_;
  ParameterSet parameters_;

  std::unique_ptr<Publisher<stap::msg::ComponentStatusPubSubType>> status_publisher_;
  std::unique_ptr<Publisher<stap::msg::ComponentStatusV2PubSubType>> status_v2_publisher_;
  const uint32_t restarts_ = restarts_from_environment();
  std::unique_ptr<ServiceServer<stap::msg::GetLifecycleStateRequestPubSubType,
                                stap::msg::GetLifecycleStateReplyPubSubType>> get_state_service_;
  std::unique_ptr<ServiceServer<stap::msg::ChangeLifecycleStateRequestPubSubType,
                                stap::msg::ChangeLifecycleStateReplyPubSubType>> change_state_service_;
  std::unique_ptr<ServiceServer<stap::msg::GetParametersRequestPubSubType,
                                stap::msg::GetParametersReplyPubSubType>> get_parameters_service_;
  std::unique_ptr<ServiceServer<stap::msg::SetParametersRequestPubSubType,
                                stap::msg::SetParametersReplyPubSubType>> set_parameters_service_;

  std::mutex heartbeat_mutex_;
  std::condition_variable heartbeat_wake_;
  bool heartbeat_stop_ = false;
  std::thread heartbeat_;
};

}  // namespace stap::dds
