#include "stap_core/config.hpp"

#include <gtest/gtest.h>

namespace {

struct Inner {
  int iterations = 20;
  std::string space = "quadtree";
  template <class Archive>
  void serialize(Archive& a) {
    a.field("iterations", iterations, "solver iterations", stap::config::Range{1, 500});
    a.field("space", space, "collision space", stap::config::Choices{"quadtree", "simple"});
  }
};

struct Outer {
  double time_step = 1.0 / 240;
  bool verbose = false;
  std::vector<double> gains = {1.0, 2.0};
  std::array<double, 3> offset = {0, 0, 0.25};
  Inner solver;
  template <class Archive>
  void serialize(Archive& a) {
    a.field("time_step", time_step, "physics step [s]", stap::config::Range{1e-4, 0.05});
    a.field("verbose", verbose);
    a.field("gains", gains);
    a.field("offset", offset);
    a.field("solver", solver);
  }
};

std::string error_of(const std::string& yaml) {
  Outer config;
  try {
    stap::config::load_config(YAML::Load(yaml), config);
  } catch (const stap::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, LoadsNestedFieldsAndKeepsDefaults) {
  Outer config;
  stap::config::load_config(YAML::Load("{time_step: 0.01, solver: {space: simple}, offset: [1, 2, 3]}"), config);
  EXPECT_DOUBLE_EQ(config.time_step, 0.01);
  EXPECT_EQ(config.solver.space, "simple");
  EXPECT_EQ(config.solver.iterations, 20);
  EXPECT_DOUBLE_EQ(config.offset[2], 3.0);
  EXPECT_EQ(config.gains.size(), 2u);
}

TEST(Config, UnknownKeyIsNamedWithItsPath) {
  const std::string message = error_of("{solver: {iteratons: 3}}");
  EXPECT_NE(message.find("'solver.iteratons'"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key"), std::string::npos) << message;
  EXPECT_NE(message.find("iterations"), std::string::npos) << "lists the known keys: " << message;
}

TEST(Config, WrongTypesAreRejected) {
  EXPECT_NE(error_of("{time_step: fast}").find("'time_step': expected a number"), std::string::npos);
  EXPECT_NE(error_of("{solver: {iterations: 2.5}}").find("expected an integer"), std::string::npos);
  EXPECT_NE(error_of("{verbose: maybe}").find("expected a boolean"), std::string::npos);
  EXPECT_NE(error_of("{offset: [1, 2]}").find("list of 3"), std::string::npos);
  EXPECT_NE(error_of("{solver: 3}").find("expected a mapping"), std::string::npos);
  EXPECT_NE(error_of("{time_step: .nan}").find("finite"), std::string::npos);
}

TEST(Config, RangesAndChoicesAreEnforced) {
  EXPECT_NE(error_of("{time_step: 1.0}").find("out of range"), std::string::npos);
  EXPECT_NE(error_of("{solver: {space: octree}}").find("one of {quadtree, simple}"), std::string::npos);
  EXPECT_EQ(error_of("{time_step: 0.01}"), "");
}

TEST(Config, FailedLoadLeavesTheStructUntouched) {
  Outer config;
  EXPECT_THROW(stap::config::load_config(YAML::Load("{time_step: 0.01, verbose: maybe}"), config),
               stap::ConfigError);
  EXPECT_DOUBLE_EQ(config.time_step, 1.0 / 240);
}

TEST(Config, YamlRoundTrip) {
  Outer config;
  config.time_step = 0.02;
  config.solver.space = "simple";
  Outer copy;
  stap::config::load_config(stap::config::to_yaml(config), copy);
  EXPECT_DOUBLE_EQ(copy.time_step, 0.02);
  EXPECT_EQ(copy.solver.space, "simple");
}

TEST(Config, SetAndGetOneKey) {
  Outer config;
  const Outer updated = stap::config::set_config_key(config, "solver.iterations", YAML::Load("50"));
  EXPECT_EQ(updated.solver.iterations, 50);
  EXPECT_EQ(config.solver.iterations, 20);
  EXPECT_EQ(stap::config::get_config_key(updated, "solver.iterations").as<int>(), 50);
  EXPECT_THROW(stap::config::set_config_key(config, "solver.iterations", YAML::Load("0")), stap::ConfigError);
  EXPECT_THROW(stap::config::set_config_key(config, "nope", YAML::Load("1")), stap::ConfigError);
  EXPECT_THROW(stap::config::get_config_key(config, "solver.nope"), stap::ConfigError);
}

TEST(Config, DescribeListsLeavesWithConstraints) {
  const auto fields = stap::config::describe_config(Outer{});
  ASSERT_EQ(fields.size(), 6u);
  EXPECT_EQ(fields[4].key, "solver.iterations");
  EXPECT_EQ(fields[4].constraint, "in [1, 500]");
}

}  // namespace
