// planner_server's plan requests through its service (PlanningService, the component without DDS) with the
// committed skill library in process. Its limits are set small (10 ms per plan, batches of 16, one thread) so
// that an accepted request is cut off quickly; validation is the same code. Refusals are
// stap::InvalidArgumentError naming the field, stap::NotFoundError (an unknown preset) and stap::ConfigError
// (a bad preset file).

#include "planner_server/planning_service.hpp"
#include "stap_core/errors.hpp"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_nn/skill_library.hpp"
#include "stap_nn/thread_pool.hpp"
#include "stap_planning/skill_models.hpp"
#include "typed_input.hpp"

namespace {

planner_server::PlanningService& service() {
  static const auto library = stap::nn::SkillLibrary::load(STAP_FUZZ_SOURCE_DIR "/models", {});
  static stap::nn::ThreadPool pool(1);
  static stap::planning::LibrarySkillModels models(*library, &pool, {16, true});
  static planner_server::PlanningService instance(
      [] {
        planner_server::PlannerServerConfig config;
        config.planners_dir = STAP_FUZZ_SOURCE_DIR "/config/planners";
        config.default_timeout_s = 0.01;
        config.max_timeout_s = 0.01;
        config.max_sample_budget = 256;
        config.max_steps = 4;
        config.max_batch = 16;
        config.num_threads = 1;
        return config;
      }(),
      models);
  return instance;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const stap::fuzz::TypedInput input = stap::fuzz::typed_input(data, size);
  stap::fuzz::dispatch<stap::msg::PlanRequestPubSubType>(input, [](const stap::msg::PlanRequest& request) {
    try {
      (void)service().plan(request);
    } catch (const stap::InvalidArgumentError& e) {
      stap::fuzz::refused(e);
    } catch (const stap::NotFoundError& e) {
      stap::fuzz::refused(e);
    } catch (const stap::ConfigError& e) {
      stap::fuzz::refused(e);
    }
  });
  return 0;
}
