// skill_server's requests through its service (SkillService, the component without DDS) over the committed
// skill library (models/): policy_action and rollout. The server's limits are set small (batch, steps, top_k,
// one thread) so that an accepted request costs a few milliseconds; validation is the same code. Refusals are
// stap::InvalidArgumentError naming the field.

#include "skill_server/skill_service.hpp"
#include "stap_core/errors.hpp"
#include "stap_interfaces/msg/SkillsPubSubTypes.h"
#include "typed_input.hpp"

namespace {

skill_server::SkillService& service() {
  static skill_server::SkillService instance([] {
    skill_server::SkillServerConfig config;
    config.library_directory = STAP_FUZZ_SOURCE_DIR "/models";
    config.uncertainty = "ensemble";
    config.max_batch = 8;
    config.max_top_k = 2;
    config.max_steps = 4;
    config.num_threads = 1;
    return config;
  }());
  return instance;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const stap::fuzz::TypedInput input = stap::fuzz::typed_input(data, size);
  stap::fuzz::dispatch<stap::msg::PolicyActionRequestPubSubType>(input, [](const stap::msg::PolicyActionRequest& r) {
    try {
      (void)service().policy_action(r);
    } catch (const stap::InvalidArgumentError& e) {
      stap::fuzz::refused(e);
    }
  });
  stap::fuzz::dispatch<stap::msg::RolloutRequestPubSubType>(input, [](const stap::msg::RolloutRequest& r) {
    try {
      (void)service().rollout(r);
    } catch (const stap::InvalidArgumentError& e) {
      stap::fuzz::refused(e);
    }
  });
  return 0;
}
