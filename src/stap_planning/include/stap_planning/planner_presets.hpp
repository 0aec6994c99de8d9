#pragma once

/// @file
/// Named planner settings (config/planners/<preset>.yaml) and the factory that turns a method name into a
/// planner. Methods: random_shooting, policy_shooting, random_cem, policy_cem (STAP), greedy, oracle,
/// ensemble_policy_cem and scod_policy_cem (policy CEM that drops the most uncertain samples per step, by the
/// std of the critic ensemble / Q-heads, or by SCOD's as in the reference) and lcb_policy_cem (policy CEM on
/// Q mean − α·std, with the ensemble's std).
///
/// Preset files are found like task files (first match): an explicit directory; $STAP_PLANNERS_DIR;
/// share/stap_planning/planners/ beside the lib/ directory of this library; the source tree's config/planners/.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "stap_core/task_simulator.hpp"
#include "stap_planning/sampling_planners.hpp"

namespace stap::planning {

struct PlannerPreset {
  std::string name = "cpu";
  ShootingConfig random_shooting;
  ShootingConfig policy_shooting;
  CemConfig random_cem;
  CemConfig policy_cem;
  CemConfig ensemble_policy_cem;
  CemConfig scod_policy_cem;
  CemConfig lcb_policy_cem;
  CemConfig oracle;

  /// The built-in defaults (the cpu preset's values).
  PlannerPreset();

  template <class Archive>
  void serialize(Archive& a) {
    a.field("name", name, "preset name");
    a.field("random_shooting", random_shooting, "random shooting");
    a.field("policy_shooting", policy_shooting, "policy shooting");
    a.field("random_cem", random_cem, "random CEM");
    a.field("policy_cem", policy_cem, "policy CEM (STAP)");
    a.field("ensemble_policy_cem", ensemble_policy_cem,
            "policy CEM without the samples of the largest ensemble (or Q-heads) std");
    a.field("scod_policy_cem", scod_policy_cem, "policy CEM without the samples of the largest SCOD std");
    a.field("lcb_policy_cem", lcb_policy_cem, "policy CEM on the lower confidence bound");
    a.field("oracle", oracle, "CEM scored in the simulator");
  }
};

/// Every method make_planner knows, in the order of the reference's figures.
const std::vector<std::string>& planner_methods();
/// Whether `method` plans against the simulator (and so is executed open loop, as in the reference).
bool method_uses_simulator(const std::string& method);
/// The uncertainty model `method` plans with, by nn::library_uncertainty_names(): "scod" for scod_policy_cem,
/// "ensemble" for ensemble_policy_cem and lcb_policy_cem, "none" for the others and for an entry of `preset`
/// that does not use the std.
std::string method_uncertainty(const std::string& method, const PlannerPreset& preset);
/// Whether `method` needs an uncertainty model (method_uncertainty is not "none").
bool method_needs_uncertainty(const std::string& method, const PlannerPreset& preset);
/// Whether models whose q_std comes from `available` serve a method that needs `required`: the same name, or
/// the Q-heads' spread for the ensemble (what a dataset skill without an ensemble file gives).
bool uncertainty_serves(const std::string& required, const std::string& available);
/// @throws stap::InvalidArgumentError when `models` cannot give `method` its uncertainty for `problem`,
///         naming what it needs and what the models have.
void check_method_uncertainty(const std::string& method, const PlannerPreset& preset, const SkillModels& models,
                              const PlanningProblem& problem);

/// The preset directory by the rule of the file comment. @throws stap::NotFoundError if none exists.
std::filesystem::path resolve_planners_dir(const std::filesystem::path& explicit_dir = {});
/// Names of the presets (file stems) in the resolved directory, sorted.
std::vector<std::string> list_planner_presets(const std::filesystem::path& dir = {});
/// Loads `<dir>/<name>.yaml`, or `name` itself when it is a path to a .yaml file.
/// @throws stap::NotFoundError naming the available presets; stap::ConfigError for a bad key or value.
PlannerPreset load_planner_preset(const std::string& name, const std::filesystem::path& dir = {});

/// A planner for `method` with `preset`'s settings. `simulator` is needed by the oracle only (borrowed).
/// @throws stap::InvalidArgumentError for an unknown method (listing the known ones) or the oracle
///         without a simulator.
std::unique_ptr<Planner> make_planner(const std::string& method, const PlannerPreset& preset, SkillModels& models,
                                      TaskSimulator* simulator = nullptr);

}  // namespace stap::planning
