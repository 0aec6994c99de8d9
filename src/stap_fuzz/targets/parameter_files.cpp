// Parameter files (--params-file of every component): the input is the file. stap_dds reads the section of
// each component and the component loads it into its parameter struct, as at start-up. Refusals are
// stap::ConfigError naming the key.

#include "executive/executive.hpp"
#include "fuzz_support.hpp"
#include "motion_server/transit_service.hpp"
#include "planner_server/planning_service.hpp"
#include "sim_server/sim_server.hpp"
#include "skill_server/skill_service.hpp"
#include "stap_core/config.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/parameters.hpp"
#include "task_planner_server/enumeration_service.hpp"
#include "temp_file.hpp"

namespace {

template <class Config>
void load_section(const std::string& file, const std::string& component) {
  try {
    const YAML::Node values = stap::dds::read_parameter_file(file, component);
    if (!values || values.IsNull()) return;
    Config config;
    stap::config::load_config(values, config);
    (void)stap::config::to_yaml(config);
  } catch (const stap::ConfigError& e) {
    stap::fuzz::refused(e);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file =
      stap::fuzz::write_scratch("params.yaml", std::string_view(reinterpret_cast<const char*>(data), size)).string();
  load_section<sim_server::SimServerConfig>(file, "sim_server");
  load_section<motion_server::MotionServerConfig>(file, "motion_server");
  load_section<skill_server::SkillServerConfig>(file, "skill_server");
  load_section<planner_server::PlannerServerConfig>(file, "planner_server");
  load_section<executive::ExecutiveConfig>(file, "executive");
  load_section<task_planner_server::TaskPlannerConfig>(file, "task_planner_server");
  return 0;
}
