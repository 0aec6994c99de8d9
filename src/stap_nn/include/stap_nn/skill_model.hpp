#pragma once

/// @file
/// What every learned model of one skill (SAC, dynamics, ensemble) records and is checked against: its kind,
/// the skill and the environment's state layout, normalisation and simulator preset.

#include <string>

#include "stap_core/environment.hpp"
#include "stap_nn/model_file.hpp"

namespace stap::nn {

/// A manifest with kind, skill, layout, normalisation and preset filled from `environment`.
ModelManifest skill_manifest(const std::string& kind, const SkillEnvironmentInfo& environment);

/// Expectations of those fields (networks left to the caller); an empty preset is not checked.
ModelExpectations skill_expectations(const std::string& kind, const SkillEnvironmentInfo& environment);

}  // namespace stap::nn
