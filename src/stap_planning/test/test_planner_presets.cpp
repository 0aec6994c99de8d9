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

}  // namespace
}  // namespace stap::planning
