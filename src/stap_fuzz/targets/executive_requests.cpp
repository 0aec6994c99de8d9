// The executive's solve and solve_v2 requests, checked by the library validators the executive calls before
// the world moves (its own checks live in the component's private sources): the method and limits
// (planner_server::PlanningService), the skeleton and the snapshot (planner_server / sim_server conversions),
// the task and the TAMP problem by name (stap_sim, task_planner_server) and the skeleton against a given scene
// (stap_planning). Refusals are stap::InvalidArgumentError and stap::NotFoundError.

#include "planner_server/conversions.hpp"
#include "planner_server/planning_service.hpp"
#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_interfaces/msg/SolveV2PubSubTypes.h"
#include "stap_planning/skill_models.hpp"
#include "stap_sim/task_spec.hpp"
#include "task_planner_server/pddl_files.hpp"
#include "typed_input.hpp"

namespace {

constexpr long long kMaxSampleBudget = 100000000;  // ExecutiveConfig's defaults
constexpr double kMaxTimeout = 600.0;

// The checks both requests share, in the executive's order.
template <class Request>
void check_common(const Request& request) {
  (void)planner_server::PlanningService::checked_method(request.method());
  planner_server::PlanningService::check_limits(request.sample_budget(), request.timeout_s(), kMaxSampleBudget,
                                                kMaxTimeout);
  const auto skeleton = planner_server::skeleton_from_message(request.skeleton(), "skeleton");
  if (!request.task().empty()) {
    (void)stap::sim::load_task(request.task(), STAP_FUZZ_SOURCE_DIR "/config/tasks");
  } else if (!request.snapshot().state().objects().empty()) {
    const stap::WorldSnapshot given = sim_server::from_message(request.snapshot());
    if (!skeleton.empty()) {
      (void)stap::planning::make_planning_problem(given, skeleton, stap::planning::TableSkillSignatures{});
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const stap::fuzz::TypedInput input = stap::fuzz::typed_input(data, size);
  stap::fuzz::dispatch<stap::msg::SolveRequestPubSubType>(input, [](const stap::msg::SolveRequest& request) {
    stap::fuzz::refusing<stap::InvalidArgumentError, stap::NotFoundError>([&] { check_common(request); });
  });
  stap::fuzz::dispatch<stap::msg::SolveRequestV2PubSubType>(input, [](const stap::msg::SolveRequestV2& request) {
    stap::fuzz::refusing<stap::InvalidArgumentError, stap::NotFoundError>([&] {
      if (!request.problem().empty()) {
        (void)task_planner_server::load_tamp_problem(request.problem(), STAP_FUZZ_SOURCE_DIR "/config/pddl");
      }
      check_common(request);
    });
  });
  return 0;
}
