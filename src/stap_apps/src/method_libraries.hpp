#pragma once

// The skill libraries an evaluation's methods plan with: one per uncertainty model they need (none for
// policy CEM, the ensemble for ensemble_policy_cem and lcb_policy_cem, SCOD for scod_policy_cem), loaded once
// and shared by the methods that need the same one.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "stap_nn/skill_library.hpp"
#include "stap_planning/planner_presets.hpp"

namespace stap::apps {

class MethodLibraries {
 public:
  /// Loads `models` once per distinct planning::method_uncertainty of `methods` (SCOD factors missing from
  /// `scod_cache`, "" = the default, are fitted now). @throws what nn::SkillLibrary::load throws.
  MethodLibraries(const std::string& models, const std::vector<std::string>& methods,
                  const planning::PlannerPreset& preset, const std::string& scod_cache);

  /// The library `method` (one of the constructor's) plans with.
  const nn::SkillLibrary& library(const std::string& method) const;

 private:
  std::map<std::string, std::unique_ptr<nn::SkillLibrary>> by_uncertainty_;
  std::map<std::string, std::string> uncertainty_of_;
};

}  // namespace stap::apps
