// motion_server's plan_transit requests through plan_transit() (the component without DDS). Validation runs
// first; an accepted request then plans with a 1 ms budget (the server's max_time_limit is set to its
// smallest value), so one input stays well under 100 ms. Refusals are stap::InvalidArgumentError naming the
// field.

#include "motion_server/transit_service.hpp"
#include "stap_core/errors.hpp"
#include "stap_interfaces/msg/MotionPubSubTypes.h"
#include "typed_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const motion_server::MotionServerConfig config = [] {
    motion_server::MotionServerConfig c;
    c.planner.time_limit = 1e-3;
    c.max_time_limit = 1e-3;
    c.max_samples = 1000;
    return c;
  }();
  static const stap::motion::PandaModel model;
  const stap::fuzz::TypedInput input = stap::fuzz::typed_input(data, size);
  stap::fuzz::dispatch<stap::msg::PlanTransitRequestPubSubType>(input, [](const stap::msg::PlanTransitRequest& r) {
    try {
      (void)motion_server::plan_transit(r, config, model);
    } catch (const stap::InvalidArgumentError& e) {
      stap::fuzz::refused(e);
    }
  });
  return 0;
}
