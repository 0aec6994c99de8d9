#pragma once

#include <array>
#include <optional>

/// A sim_server as the planners' stap::TaskSimulator: snapshot() is `<sim>/get_world_state`, restore() is
/// `<sim>/set_world_state`, execute() is `<sim>/execute_primitive`; reset() generates a task's scene.

#include <chrono>
#include <memory>
#include <string>

#include "stap_core/task_simulator.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_interfaces/msg/SimulatorPubSubTypes.h"

namespace executive {

class SimServerTask : public stap::TaskSimulator {
 public:
  SimServerTask(std::shared_ptr<stap::dds::Participant> participant, const std::string& service,
                std::chrono::milliseconds timeout);

  /// `<sim>/reset` to `task` (a name of config/tasks) with `seed`; the generated scene.
  stap::WorldSnapshot reset(const std::string& task, std::uint64_t seed);
  /// `<sim>/reset` to an inline task (`task_yaml`, as config/tasks writes one) with `seed`.
  stap::WorldSnapshot reset_inline(const std::string& task_yaml, std::uint64_t seed);
  /// Errors of all calls: stap::InvalidArgumentError when sim_server answers INVALID_ARGUMENT (an unknown
  /// task, skill or object, a wrong arity, ...), stap::dds::ServiceError with its code otherwise (TIMEOUT
  /// when it does not answer).
  stap::WorldSnapshot snapshot() const override;
  void restore(const stap::WorldSnapshot& snapshot) override;
  stap::TaskStepOutcome execute(const stap::SkeletonStep& step, const stap::ActionVector& action) override;

  /// Empty while sim_server is alive; once the clients here saw it die (and no live one came back), or a new
  /// sim_server appeared since mark_world (a restarted one, without the world of the solve), what to tell the
  /// caller. Calls answered after that throw stap::dds::ServiceError UNAVAILABLE with it.
  std::string lost() const;
  /// The world of the solve is set up: a sim_server that appears from now on does not have it.
  void mark_world() { world_servers_ = servers_matched(); }
  /// A new solve: no world set up yet.
  void forget_world() { world_servers_.reset(); }

  const std::string& service() const { return service_; }
  void set_timeout(std::chrono::milliseconds timeout) { options_.timeout = timeout; }

 private:
  template <class Req, class Rep>
  using Client = stap::dds::ServiceClient<Req, Rep>;
  template <class Reply>
  Reply checked(Reply reply, const char* call) const;
  /// Reply writers matched so far, per client (reset, get, set, execute).
  std::array<std::uint64_t, 4> servers_matched() const;

  std::shared_ptr<stap::dds::Participant> participant_;
  // servers_matched() at mark_world; empty: not marked. A client that had matched no server by then (its
  // discovery still under way, slower with DDS Security) matching one later is not a restart.
  std::optional<std::array<std::uint64_t, 4>> world_servers_;
  std::string service_;
  stap::dds::CallOptions options_;
  mutable Client<stap::msg::ResetRequestPubSubType, stap::msg::ResetReplyPubSubType> reset_;
  mutable Client<stap::msg::GetStateRequestPubSubType, stap::msg::GetStateReplyPubSubType> get_;
  mutable Client<stap::msg::SetStateRequestPubSubType, stap::msg::SetStateReplyPubSubType> set_;
  mutable Client<stap::msg::ExecutePrimitiveRequestPubSubType, stap::msg::ExecutePrimitiveReplyPubSubType> execute_;
};

}  // namespace executive
