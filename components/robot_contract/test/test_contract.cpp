// The robot contract (contract.hpp) against sim_server and the scripted fake robot.
// Domains 136-147 belong to this file (kContractDomains from each backend's first).
#include "robot_contract/contract.hpp"
#include "robot_contract/scripted_robot.hpp"
#include "sim_server/sim_server.hpp"

namespace robot_contract {
namespace {

struct SimServerBackend {
  static constexpr int kFirstDomain = 136;
  static std::unique_ptr<stap::dds::Component> make(const std::string& name, int domain) {
    return stap::dds::testing::make_component<sim_server::SimServer>(name, domain);
  }
};

struct ScriptedRobotBackend {
  static constexpr int kFirstDomain = SimServerBackend::kFirstDomain + kContractDomains;
  static std::unique_ptr<stap::dds::Component> make(const std::string& name, int domain) {
    return stap::dds::testing::make_component<ScriptedRobotServer>(name, domain);
  }
};

INSTANTIATE_TYPED_TEST_SUITE_P(SimServer, RobotContract, ::testing::Types<SimServerBackend>, );
INSTANTIATE_TYPED_TEST_SUITE_P(ScriptedRobot, RobotContract, ::testing::Types<ScriptedRobotBackend>, );

}  // namespace
}  // namespace robot_contract
