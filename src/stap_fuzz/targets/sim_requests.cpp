// sim_server's requests, validated as the server does before it touches the world: reset's task_yaml (or task
// name), set_world_state's snapshot (then restored into a simulator, as the server does) and
// execute_primitive's call. Scene generation and executing a primitive are simulation, not validation, and are
// left out (the world a primitive would run in is built, not stepped). Refusals are stap::InvalidArgumentError (the scene and call checks, TaskSpecError) and
// stap::NotFoundError (an unknown task, a held object not in the scene).

#include "stap_interfaces/msg/SimulatorPubSubTypes.h"
#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_sim/simulator.hpp"
#include "stap_sim/task_spec.hpp"
#include "typed_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stap::sim::Simulator simulator;
  const stap::fuzz::TypedInput input = stap::fuzz::typed_input(data, size);
  stap::fuzz::dispatch<stap::msg::ResetRequestPubSubType>(input, [](const stap::msg::ResetRequest& request) {
    stap::fuzz::refusing<stap::InvalidArgumentError, stap::NotFoundError>([&] {
      if (!request.task_yaml().empty()) {
        (void)stap::sim::parse_task_spec(request.task_yaml(), "task_yaml");
      } else {
        (void)stap::sim::load_task(request.task(), STAP_FUZZ_SOURCE_DIR "/config/tasks");
      }
    });
  });
  stap::fuzz::dispatch<stap::msg::SetStateRequestPubSubType>(input, [](const stap::msg::SetStateRequest& request) {
    stap::fuzz::refusing<stap::InvalidArgumentError, stap::NotFoundError>([&] {
      const stap::WorldSnapshot snapshot = sim_server::from_message(request.snapshot());
      if (request.observation_only()) {
        simulator.restore(snapshot.observation(), snapshot.objects);
      } else {
        simulator.restore(snapshot);
      }
      // restore() only stores the state; the physics world of the next primitive is built here, without a
      // single step (a scene ODE cannot build must be refused by restore, not abort that primitive).
      simulator.settle(0.0);
    });
  });
  stap::fuzz::dispatch<stap::msg::ExecutePrimitiveRequestPubSubType>(
      input, [](const stap::msg::ExecutePrimitiveRequest& request) {
        stap::fuzz::refusing<stap::InvalidArgumentError, stap::NotFoundError>([&] { (void)sim_server::from_message(request.call()); });
      });
  return 0;
}
