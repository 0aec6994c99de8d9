// Planner presets (config/planners/<name>.yaml, chosen by name in every solve request): the input is the
// preset file, loaded through the same lookup the planner server uses. Refusals are stap::ConfigError
// naming the key (stap::NotFoundError cannot happen: the file is there).

#include "fuzz_support.hpp"
#include "stap_core/errors.hpp"
#include "stap_planning/planner_presets.hpp"
#include "temp_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  stap::fuzz::write_scratch("fuzz.yaml", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const stap::planning::PlannerPreset preset = stap::planning::load_planner_preset("fuzz", stap::fuzz::scratch_dir());
    for (const std::string& method : stap::planning::planner_methods()) {
      (void)stap::planning::method_needs_uncertainty(method, preset);
    }
  } catch (const stap::ConfigError& e) {
    stap::fuzz::refused(e);
  }
  return 0;
}
