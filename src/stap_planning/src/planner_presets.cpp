#include "stap_planning/planner_presets.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>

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
  scod_policy_cem = policy_cem;
  scod_policy_cem.objective.uncertainty_filter_per_step = 10;
  lcb_policy_cem = policy_cem;
  lcb_policy_cem.objective.kind = "lcb";
  oracle = policy_cem;
  oracle.samples = 200;
  oracle.iterations = 5;
}

const std::vector<std::string>& planner_methods() {
  static const std::vector<std::string> methods{"policy_cem",     "policy_shooting", "random_cem",     "random_shooting",
                                                "greedy",         "oracle",          "scod_policy_cem", "lcb_policy_cem"};
  return methods;
}

bool method_uses_simulator(const std::string& method) { return method == "oracle"; }

bool method_needs_uncertainty(const std::string& method, const PlannerPreset& preset) {
  if (method == "scod_policy_cem") return preset.scod_policy_cem.objective.needs_uncertainty();
  if (method == "lcb_policy_cem") return preset.lcb_policy_cem.objective.needs_uncertainty();
  return false;
}

namespace {

fs::path source_planners_dir() { return fs::path(STAP_PLANNING_SOURCE_PLANNERS_DIR); }

fs::path installed_planners_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&installed_planners_dir), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const fs::path library = fs::weakly_canonical(fs::path(info.dli_fname), ec);
  if (ec) return {};
  return library.parent_path().parent_path() / "share" / "stap_planning" / "planners";
}

}  // namespace

fs::path resolve_planners_dir(const fs::path& explicit_dir) {
  std::error_code ec;
  if (!explicit_dir.empty()) {
    if (!fs::is_directory(explicit_dir, ec)) {
      throw NotFoundError("planner presets directory '" + explicit_dir.string() + "' does not exist");
    }
    return explicit_dir;
  }
  if (const char* env = std::getenv("STAP_PLANNERS_DIR"); env != nullptr && *env != '\0') {
    if (!fs::is_directory(env, ec)) throw NotFoundError(std::string("STAP_PLANNERS_DIR '") + env + "' does not exist");
    return env;
  }
  for (const fs::path& candidate : {installed_planners_dir(), source_planners_dir()}) {
    if (!candidate.empty() && fs::is_directory(candidate, ec)) return candidate;
  }
  throw NotFoundError("no planner presets directory: set STAP_PLANNERS_DIR or install share/stap_planning/planners");
}

std::vector<std::string> list_planner_presets(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(resolve_planners_dir(dir))) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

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
  for (const CemConfig* c : {&preset.random_cem, &preset.policy_cem, &preset.scod_policy_cem, &preset.lcb_policy_cem,
                             &preset.oracle}) {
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
