#include "stap_nn/skill_model.hpp"

namespace stap::nn {

ModelManifest skill_manifest(const std::string& kind, const SkillEnvironmentInfo& environment) {
  ModelManifest m;
  m.kind = kind;
  m.skill = environment.skill;
  m.state_layout = environment.state_layout;
  m.normalization = environment.normalization;
  m.simulator_preset = environment.simulator_preset;
  return m;
}

ModelExpectations skill_expectations(const std::string& kind, const SkillEnvironmentInfo& environment) {
  ModelExpectations e;
  e.kind = kind;
  e.skill = environment.skill;
  e.state_layout = environment.state_layout;
  e.normalization = environment.normalization;
  if (!environment.simulator_preset.empty()) e.simulator_preset = environment.simulator_preset;
  return e;
}

}  // namespace stap::nn
