// The services every component has (stap_dds's Component): get_state / change_state (lifecycle) and
// get_parameters / set_parameters. The Component itself needs a DDS participant, so this target runs the
// same library code it delegates to: the lifecycle names of a decoded transition, and stap_dds::ParameterSet
// bound to a real component's parameters (motion_server's, which nest the transit planner's), fed the way
// set_parameters feeds it (each value_yaml through YAML::Load, then all-or-nothing). Refusals are
// YAML::Exception (answered "value is not YAML") and stap::ConfigError naming the key.

#include <mutex>

#include "motion_server/transit_service.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/component.hpp"
#include "stap_dds/parameters.hpp"
#include "stap_interfaces/msg/ComponentPubSubTypes.h"
#include "typed_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::mutex mutex;
  static motion_server::MotionServerConfig config;
  static stap::dds::ParameterSet parameters = stap::dds::ParameterSet::bind(&config, &mutex);
  const stap::fuzz::TypedInput input = stap::fuzz::typed_input(data, size);

  stap::fuzz::dispatch<stap::msg::ChangeLifecycleStateRequestPubSubType>(
      input, [](const stap::msg::ChangeLifecycleStateRequest& request) {
        (void)stap::dds::to_string(request.transition());
      });
  stap::fuzz::dispatch<stap::msg::GetParametersRequestPubSubType>(input, [](const stap::msg::GetParametersRequest& r) {
    const auto fields = parameters.describe();
    for (const std::string& name : r.names()) {
      for (const auto& field : fields) (void)(field.key == name);
    }
  });
  stap::fuzz::dispatch<stap::msg::SetParametersRequestPubSubType>(input, [](const stap::msg::SetParametersRequest& r) {
    std::vector<std::pair<std::string, YAML::Node>> changes;
    try {
      for (const auto& parameter : r.parameters()) changes.emplace_back(parameter.name(), YAML::Load(parameter.value_yaml()));
    } catch (const YAML::Exception& e) {
      stap::fuzz::refused(e);
      return;
    }
    try {
      parameters.set(changes);
    } catch (const stap::ConfigError& e) {
      stap::fuzz::refused(e);
    }
    config = motion_server::MotionServerConfig{};  // every input starts from the defaults
  });
  return 0;
}
