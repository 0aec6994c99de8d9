#include "stap_planning/planner_presets.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "toy_models.hpp"

namespace stap::planning {
namespace {

TEST(PlannerPresets, ShippedPresetsLoad) {
  const std::vector<std::string> names = list_planner_presets();
  EXPECT_NE(std::find(names.begin(), names.end(), "cpu"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "paper"), names.end());
  const PlannerPreset cpu = load_planner_preset("cpu");
  EXPECT_EQ(cpu.name, "cpu");
  EXPECT_FALSE(cpu.policy_cem.scale_samples_by_horizon);
  const PlannerPreset paper = load_planner_preset("paper");
  EXPECT_EQ(paper.policy_cem.samples, 10000);
  EXPECT_TRUE(paper.policy_cem.scale_samples_by_horizon);
  EXPECT_EQ(paper.random_shooting.samples, 100000);
  EXPECT_EQ(paper.oracle.samples, 200);
  EXPECT_EQ(paper.oracle.iterations, 5);
}

TEST(PlannerPresets, BadPresetsAreNamed) {
  try {
    load_planner_preset("no_such_preset");
    FAIL();
  } catch (const NotFoundError& e) {
    EXPECT_NE(std::string(e.what()).find("cpu"), std::string::npos) << e.what();
  }
  const std::string file = ::testing::TempDir() + "bad_preset.yaml";
  std::ofstream(file) << "policy_cem: {samples: -3}\n";
  try {
    load_planner_preset(file);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("policy_cem.samples"), std::string::npos) << e.what();
  }
}

TEST(PlannerPresets, FactoryKnowsEveryMethod) {
  test::ToyModels models;
  PlannerPreset preset;
  for (const std::string& method : planner_methods()) {
    if (method_uses_simulator(method)) continue;
    EXPECT_EQ(make_planner(method, preset, models)->name(), method);
  }
  EXPECT_TRUE(method_needs_uncertainty("scod_policy_cem", preset));
  EXPECT_FALSE(method_needs_uncertainty("policy_cem", preset));
  try {
    make_planner("magic", preset, models);
    FAIL();
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("policy_cem"), std::string::npos);
  }
}

// The filter planners' names say whose std they filter by: ensemble_policy_cem the ensemble's (or the
// Q-heads'), scod_policy_cem SCOD's; both shipped presets have both, and the name of the old meaning
// (scod_ensemble, say) is no method.
TEST(PlannerPresets, UncertaintyMethodsNameTheirModel) {
  for (const char* name : {"cpu", "paper"}) {
    const PlannerPreset p = load_planner_preset(name);
    EXPECT_GT(p.ensemble_policy_cem.objective.uncertainty_filter_per_step, 0) << name;
    EXPECT_GT(p.scod_policy_cem.objective.uncertainty_filter_per_step, 0) << name;
    EXPECT_EQ(method_uncertainty("ensemble_policy_cem", p), "ensemble") << name;
    EXPECT_EQ(method_uncertainty("scod_policy_cem", p), "scod") << name;
    EXPECT_EQ(method_uncertainty("lcb_policy_cem", p), "ensemble") << name;
    EXPECT_EQ(method_uncertainty("policy_cem", p), "none") << name;
  }
  EXPECT_TRUE(uncertainty_serves("ensemble", "critic_heads"));
  EXPECT_FALSE(uncertainty_serves("scod", "ensemble"));
  EXPECT_FALSE(uncertainty_serves("ensemble", "scod"));
  EXPECT_TRUE(uncertainty_serves("none", "none"));

  PlannerPreset preset;
  test::ToyModels models;  // its q_std is "ensemble"
  const PlanningProblem problem = test::toy_problem();
  EXPECT_NO_THROW(check_method_uncertainty("ensemble_policy_cem", preset, models, problem));
  EXPECT_NO_THROW(check_method_uncertainty("policy_cem", preset, models, problem));
  try {
    check_method_uncertainty("scod_policy_cem", preset, models, problem);
    FAIL() << "scod_policy_cem ran on the ensemble's std";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("'ensemble'"), std::string::npos) << e.what();
  }
  models.uncertainty_ = "scod";
  EXPECT_NO_THROW(check_method_uncertainty("scod_policy_cem", preset, models, problem));
  EXPECT_THROW(check_method_uncertainty("lcb_policy_cem", preset, models, problem), InvalidArgumentError);

  EXPECT_THROW(make_planner("scod_ensemble_policy_cem", preset, models), InvalidArgumentError);
  const std::string file = ::testing::TempDir() + "old_name_preset.yaml";
  std::ofstream(file) << "scod_ensemble_policy_cem: {samples: 100}\n";
  EXPECT_THROW(load_planner_preset(file), ConfigError);
}

}  // namespace
}  // namespace stap::planning
