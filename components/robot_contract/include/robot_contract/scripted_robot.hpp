#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_core/snapshot.hpp"
#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/SimulatorPubSubTypes.h"
#include "stap_interfaces/msg/WorldPubSubTypes.h"
#include "stap_sim/primitive.hpp"

namespace robot_contract {

struct ScriptedRobotConfig {
  /// Outcomes of the primitives that pass the hand checks, in order and then again from the first: "success"
  /// or a stap_sim FailureReason name ("collision", "grasp_failed", ...). Empty: every one succeeds.
  std::vector<std::string> outcomes;

  template <class Archive>
  void serialize(Archive& a) {
    a.field("outcomes", outcomes, "scripted outcomes, in order: success or a failure reason name");
  }
};

/// The outcome names a script may hold ("success" and every FailureReason name); std::nullopt when unknown.
std::optional<stap::sim::FailureReason> parse_outcome(const std::string& name);

/// The checks sim_server makes of a call before it runs it, against `world`: a known skill, its arity,
/// objects that exist and are not passed twice, the kinds each argument needs. @throws
/// stap::InvalidArgumentError (stap::NotFoundError for an unknown object) with sim_server's wording.
void check_call(const stap::sim::PrimitiveCall& call, const stap::WorldSnapshot& world);

/// A fake robot for the robot contract (contract.hpp): sim_server's services and topic without a simulator.
/// The world is what set_world_state said; a primitive is checked as sim_server checks it, fails
/// not_holding / already_holding as the simulator does, and otherwise takes the script's next outcome. It
/// moves nothing: a successful pick puts the object in hand, a successful place empties the hand. reset is
/// not served (a real cell cannot be reset to a generated scene either).
class ScriptedRobotServer : public stap::dds::Component {
 public:
  explicit ScriptedRobotServer(stap::dds::ComponentOptions options);
  ~ScriptedRobotServer() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  stap::msg::GetStateReply get_state(const stap::msg::GetStateRequest& request);
  stap::msg::SetStateReply set_state(const stap::msg::SetStateRequest& request);
  stap::msg::ExecutePrimitiveReply execute(const stap::msg::ExecutePrimitiveRequest& request);
  /// The next outcome of the script (kNone for success).
  stap::sim::FailureReason next_outcome();
  stap::msg::WorldSnapshot publish(const stap::WorldSnapshot& snapshot);

  ScriptedRobotConfig config_;
  std::mutex world_mutex_;
  std::optional<stap::WorldSnapshot> world_;
  stap::msg::WorldSnapshot latest_;
  std::size_t executed_ = 0;

  template <class Req, class Rep>
  using Server = stap::dds::ServiceServer<Req, Rep>;
  std::unique_ptr<stap::dds::Publisher<stap::msg::WorldSnapshotPubSubType>> world_publisher_;
  std::unique_ptr<Server<stap::msg::GetStateRequestPubSubType, stap::msg::GetStateReplyPubSubType>> get_service_;
  std::unique_ptr<Server<stap::msg::SetStateRequestPubSubType, stap::msg::SetStateReplyPubSubType>> set_service_;
  std::unique_ptr<Server<stap::msg::ExecutePrimitiveRequestPubSubType, stap::msg::ExecutePrimitiveReplyPubSubType>>
      execute_service_;
};

}  // namespace robot_contract
