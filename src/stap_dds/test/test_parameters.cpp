#include <gtest/gtest.h>

#include <fstream>

#include "stap_dds/parameters.hpp"

namespace stap::dds {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ParameterFile, ComponentSectionOverridesTheWildcard) {
  const auto file = write_file("p.yaml",
                               "/**:\n  parameters: {a: 1, nested: {x: 1, y: 2}}\n"
                               "me:\n  parameters: {a: 5, nested: {y: 3}}\nother:\n  parameters: {a: 9}\n");
  const YAML::Node mine = read_parameter_file(file, "me");
  EXPECT_EQ(mine["a"].as<int>(), 5);
  EXPECT_EQ(mine["nested"]["x"].as<int>(), 1);
  EXPECT_EQ(mine["nested"]["y"].as<int>(), 3);
  EXPECT_EQ(read_parameter_file(file, "someone")["a"].as<int>(), 1);
}

TEST(ParameterFile, BadShapesAreErrors) {
  EXPECT_THROW(read_parameter_file("/nonexistent.yaml", "me"), stap::ConfigError);
  const auto no_parameters_key = write_file("q.yaml", "me:\n  a: 1\n");
  try {
    read_parameter_file(no_parameters_key, "me");
    FAIL();
  } catch (const stap::ConfigError& e) {
    EXPECT_EQ(e.key(), "me.a");
  }
}

}  // namespace
}  // namespace stap::dds
