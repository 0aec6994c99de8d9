#include "stap_data/dataset_action.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "stap_data/dataset_environment.hpp"
#include "stap_sim/place_position.hpp"

namespace stap::data {
namespace {

DatasetGeneratorConfig place_config() {
  DatasetGeneratorConfig config;
  config.primitive = "place";
  return config;
}

/// Resets `environment` to the first Place episode of the dataset distribution whose target is `target`, with
/// the rack in the workspace.
void reset_to_a_place_onto(DatasetSkillEnvironment& environment, const std::string& target) {
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    environment.reset(seed);
    if (environment.arguments().at(1) == target &&
        environment.call_table().states[environment.call_table().calls[environment.call()].state].rack_in_workspace) {
      return;
    }
  }
  FAIL() << "no place(_, " << target << ") call in 500 seeds";
}

/// With the heuristic always taken and no noise, Place positions lie where the arm reaches (the pre-pose inside
/// the workspace) and cover that part of the target's top: a grid over [−1, 1]² (the primitive's map onto the
/// target's extents) gives the reachable part's bounds, which the samples must reach.
void expect_positions_cover_the_reachable_top(const std::string& target) {
  DatasetSkillEnvironment environment(place_config());
  reset_to_a_place_onto(environment, target);
  const SceneObject& object = *environment.scene().snapshot.find_object(target);
  const DatasetActionOptions defaults;
  const auto reachable = [&](double x, double y) {
    return sim::workspace_admits(sim::place_position_xy(object, object.state.pose, x, y), defaults.workspace_x_min,
                                 defaults.workspace_radius);
  };
  double grid_min_x = 1, grid_max_x = -1, grid_min_y = 1, grid_max_y = -1;
  int reachable_cells = 0;
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) {
      const double x = -1 + i / 20.0, y = -1 + j / 20.0;
      if (!reachable(x, y)) continue;
      ++reachable_cells;
      grid_min_x = std::min(grid_min_x, x);
      grid_max_x = std::max(grid_max_x, x);
      grid_min_y = std::min(grid_min_y, y);
      grid_max_y = std::max(grid_max_y, y);
    }
  }
  ASSERT_GT(reachable_cells, 40) << "the episode's " << target << " is out of reach: choose another";

  DatasetActionOptions heuristic_only;
  heuristic_only.heuristic_probability = 1.0;
  heuristic_only.noise_stddev = 0.0;
  std::mt19937_64 rng(7);
  constexpr int kSamples = 2000;
  double min_x = 1, max_x = -1, min_y = 1, max_y = -1;
  const sim::Action first = dataset_action(sim::Skill::kPlace, environment.scene().snapshot,
                                           environment.arguments(), rng, heuristic_only);
  for (int i = 0; i < kSamples; ++i) {
    const sim::Action a = dataset_action(sim::Skill::kPlace, environment.scene().snapshot,
                                         environment.arguments(), rng, heuristic_only);
    EXPECT_TRUE(reachable(a[0], a[1])) << "(" << a[0] << ", " << a[1] << ") onto " << target;
    min_x = std::min(min_x, a[0]);
    max_x = std::max(max_x, a[0]);
    min_y = std::min(min_y, a[1]);
    max_y = std::max(max_y, a[1]);
    EXPECT_EQ(a[2], first[2]) << "the height is the heuristic's, the one that meets the surface";
  }
  EXPECT_LT(min_x, grid_min_x + 0.1);
  EXPECT_GT(max_x, grid_max_x - 0.1);
  EXPECT_LT(min_y, grid_min_y + 0.1);
  EXPECT_GT(max_y, grid_max_y - 0.1);
}

TEST(DatasetAction, PlacePositionsCoverTheReachablePartOfTheRack) {
  expect_positions_cover_the_reachable_top("rack");
}

TEST(DatasetAction, PlacePositionsCoverTheReachablePartOfTheTable) {
  expect_positions_cover_the_reachable_top("table");
}

TEST(DatasetAction, IsDeterministicForItsGenerator) {
  DatasetSkillEnvironment environment(place_config());
  reset_to_a_place_onto(environment, "rack");
  std::mt19937_64 a(3), b(3);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(dataset_action(sim::Skill::kPlace, environment.scene().snapshot, environment.arguments(), a),
              dataset_action(sim::Skill::kPlace, environment.scene().snapshot, environment.arguments(), b));
  }
}

}  // namespace
}  // namespace stap::data
