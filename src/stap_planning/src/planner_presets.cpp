#include "stap_planning/planner_presets.hpp"

#include <algorithm>
#include <cstdlib>

#include "stap_core/data_directory.hpp"
#include "stap_core/errors.hpp"

namespace stap::planning {

namespace fs = std::filesystem;

PlannerPreset::PlannerPreset() {
  random_shooting.init = "random";
  random_shooting.samples = 10000;
  policy_shooting.init = "policy";
  policy_shooting.samples = 10000;
  policy_shooting.sigma = 0.3;
  random_cem.init = "random";
  random_cem.initial_sigma = 1.0;
  random_cem.samples = 1000;
  policy_cem.init = "policy";
  policy_cem.initial_sigma = 0.3;
  policy_cem.samples = 1000;
  ensemble_policy_cem = policy_cem;
  ensemble_policy_cem.objective.uncertainty_filter_per_step = 10;
  scod_policy_cem = ensemble_policy_cem;
  lcb_policy_cem = policy_cem;
  lcb_policy_cem.objective.kind = "lcb";
  oracle = policy_cem;
  oracle.samples = 200;
  oracle.iterations = 5;
}

const std::vector<std::string>& planner_methods() {
  static const std::vector<std::string> methods{"policy_cem",     "policy_shooting", "random_cem",     "random_shooting",
                                                "greedy",         "oracle",          "ensemble_policy_cem",
                                                "scod_policy_cem", "lcb_policy_cem"};
  return methods;
}

bool method_uses_simulator(const std::string& method) { return method == "oracle"; }

std::string method_uncertainty(const std::string& method, const PlannerPreset& preset) {
  if (method == "scod_policy_cem" && preset.scod_policy_cem.objective.needs_uncertainty()) return "scod";
  if (method == "ensemble_policy_cem" && preset.ensemble_policy_cem.objective.needs_uncertainty()) return "ensemble";
  if (method == "lcb_policy_cem" && preset.lcb_policy_cem.objective.needs_uncertainty()) return "ensemble";
  return "none";
}

bool method_needs_uncertainty(const std::string& method, const PlannerPreset& preset) {
  return method_uncertainty(method, preset) != "none";
}

bool uncertainty_serves(const std::string& required, const std::string& available) {
  if (required == "none" || required == available) return true;
  return required == "ensemble" && available == "critic_heads";
}

void check_method_uncertainty(const std::string& method, const PlannerPreset& preset, const SkillModels& models,
                              const PlanningProblem& problem) {
  const std::string required = method_uncertainty(method, preset);
  const std::string available = models.uncertainty_model(problem);
  if (uncertainty_serves(required, available)) return;
  throw InvalidArgumentError("method '" + method + "' plans with the " + required +
                             " std of every skill of the skeleton, but the skills' uncertainty model is '" +
                             available + "' (uncertainty: " + required + ", in-process or on the skill_server)");
}

namespace {

void this_library() {}  // its address locates the installed library

}  // namespace

fs::path resolve_planners_dir(const fs::path& explicit_dir) {
  return resolve_data_directory(
      explicit_dir, {"planner presets", "STAP_PLANNERS_DIR",
                     installed_data_directory(reinterpret_cast<const void*>(&this_library), "stap_planning", "planners"),
                     fs::path(STAP_PLANNING_SOURCE_PLANNERS_DIR)});
}

std::vector<std::string> list_planner_presets(const fs::path& dir) { return yaml_file_stems(resolve_planners_dir(dir)); }

PlannerPreset load_planner_preset(const std::string& name, const fs::path& dir) {
  fs::path file;
  std::error_code ec;
  if (fs::path(name).extension() == ".yaml" && fs::is_regular_file(name, ec)) {
    file = name;
  } else {
    file = resolve_planners_dir(dir) / (name + ".yaml");
    if (!fs::is_regular_file(file, ec)) {
      std::string known;
      for (const std::string& n : list_planner_presets(dir)) known += (known.empty() ? "" : ", ") + n;
      throw NotFoundError("no planner preset '" + name + "' (known: " + known + ")");
    }
  }
  PlannerPreset preset;
  try {
    preset = config::load_config_file<PlannerPreset>(file.string());
  } catch (const ConfigError& e) {
    throw ConfigError(e.key(), file.string() + ": " + e.what());
  }
  for (const CemConfig* c : {&preset.random_cem, &preset.policy_cem, &preset.ensemble_policy_cem,
                             &preset.scod_policy_cem, &preset.lcb_policy_cem, &preset.oracle}) {
    if (c->elites >= c->samples) throw ConfigError("", file.string() + ": a CEM entry has elites ≥ samples");
  }
  return preset;
}

std::unique_ptr<Planner> make_planner(const std::string& method, const PlannerPreset& preset, SkillModels& models,
                                      TaskSimulator* simulator) {
  if (method == "random_shooting") return std::make_unique<ShootingPlanner>(method, models, preset.random_shooting);
  if (method == "policy_shooting") return std::make_unique<ShootingPlanner>(method, models, preset.policy_shooting);
  if (method == "random_cem") return std::make_unique<CemPlanner>(method, models, preset.random_cem);
  if (method == "policy_cem") return std::make_unique<CemPlanner>(method, models, preset.policy_cem);
  if (method == "ensemble_policy_cem") {
    return std::make_unique<CemPlanner>(method, models, preset.ensemble_policy_cem);
  }
  if (method == "scod_policy_cem") return std::make_unique<CemPlanner>(method, models, preset.scod_policy_cem);
  if (method == "lcb_policy_cem") return std::make_unique<CemPlanner>(method, models, preset.lcb_policy_cem);
  if (method == "greedy") return std::make_unique<GreedyPlanner>(models);
  if (method == "oracle") {
    if (simulator == nullptr) throw InvalidArgumentError("the oracle plans in a simulator, and none was given");
    return std::make_unique<CemPlanner>(method, models, preset.oracle, std::make_unique<SimulationScorer>(*simulator));
  }
  std::string known;
  for (const std::string& m : planner_methods()) known += (known.empty() ? "" : ", ") + m;
  throw InvalidArgumentError("unknown planning method '" + method + "' (known: " + known + ")");
}

}  // namespace stap::planning
