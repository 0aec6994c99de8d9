#pragma once

#include <memory>
#include <mutex>

#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/SimulatorPubSubTypes.h"
#include "stap_interfaces/msg/WorldPubSubTypes.h"
#include "stap_sim/simulation_config.hpp"
#include "stap_sim/simulator.hpp"

namespace sim_server {

struct SimServerConfig {
  stap::sim::SimulationConfig simulation;
  /// Where task files are looked up ("" = STAP_TASKS_DIR, then the installed config/tasks).
  std::string tasks_dir;
  template <class Archive>
  void serialize(Archive& a) {
    a.field("simulation", simulation, "the ODE cell (stap_sim SimulationConfig)");
    a.field("tasks_dir", tasks_dir, "task directory; empty: STAP_TASKS_DIR, then the installed tasks");
  }
};

/// The simulated tabletop cell as a component. Services (all under the component's name):
///   reset              ResetRequest → the generated scene's snapshot (task by name or inline YAML, seed)
///   get_world_state    GetStateRequest → the current snapshot (answered even while a primitive runs)
///   set_world_state    SetStateRequest → restore a whole snapshot, or an observation alone (arm home)
///   execute_primitive  ExecutePrimitiveRequest → reward, failure reason and message, new snapshot, timing
/// and the latched topic rt/stap/<name>/world_state (WorldSnapshot) after every change.
///
/// One world, one call at a time: a mutating call that arrives while another runs gets FAILED_PRECONDITION
/// (a resend of the running request is answered once). Bad input (unknown task, skill or object, wrong
/// arity, NaN, |a| > 1) gets INVALID_ARGUMENT with the reason, and a rejected call leaves the world as it was.
class SimServer : public stap::dds::Component {
 public:
  explicit SimServer(stap::dds::ComponentOptions options);
  ~SimServer() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  stap::msg::ResetReply reset(const stap::msg::ResetRequest& request);
  stap::msg::GetStateReply get_state(const stap::msg::GetStateRequest& request);
  stap::msg::SetStateReply set_state(const stap::msg::SetStateRequest& request);
  stap::msg::ExecutePrimitiveReply execute(const stap::msg::ExecutePrimitiveRequest& request);

  /// Locks the world for a mutating call. @throws ServiceError FAILED_PRECONDITION when another call holds it.
  std::unique_lock<std::mutex> lock_world(const char* what);
  /// Publishes and caches the snapshot after a change.
  stap::msg::WorldSnapshot publish(const stap::WorldSnapshot& snapshot);

  SimServerConfig config_;
  std::mutex world_mutex_;
  std::unique_ptr<stap::sim::Simulator> simulator_;
  bool has_world_ = false;

  std::mutex latest_mutex_;
  stap::msg::WorldSnapshot latest_;

  template <class Req, class Rep>
  using Server = stap::dds::ServiceServer<Req, Rep>;
  std::unique_ptr<stap::dds::Publisher<stap::msg::WorldSnapshotPubSubType>> world_publisher_;
  std::unique_ptr<Server<stap::msg::ResetRequestPubSubType, stap::msg::ResetReplyPubSubType>> reset_service_;
  std::unique_ptr<Server<stap::msg::GetStateRequestPubSubType, stap::msg::GetStateReplyPubSubType>> get_service_;
  std::unique_ptr<Server<stap::msg::SetStateRequestPubSubType, stap::msg::SetStateReplyPubSubType>> set_service_;
  std::unique_ptr<Server<stap::msg::ExecutePrimitiveRequestPubSubType, stap::msg::ExecutePrimitiveReplyPubSubType>>
      execute_service_;
};

}  // namespace sim_server
