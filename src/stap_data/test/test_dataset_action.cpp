#include "stap_data/dataset_action.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "stap_data/dataset_environment.hpp"

namespace stap::data {
namespace {

DatasetGeneratorConfig place_config() {
  DatasetGeneratorConfig config;
  config.primitive = "place";
  return config;
}

/// Resets `environment` to the first Place episode of the dataset distribution whose target is `target`.
void reset_to_a_place_onto(DatasetSkillEnvironment& environment, const std::string& target) {
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    environment.reset(seed);
    if (environment.arguments().at(1) == target) return;
  }
  FAIL() << "no place(_, " << target << ") call in 500 seeds";
}

/// With the heuristic always taken and no noise, Place positions cover the target's whole top: each quadrant
/// of [−1, 1]² (the primitive's map onto the target's extents) gets its share and the samples reach its edges.
void expect_positions_cover_the_whole_top(const std::string& target) {
  DatasetSkillEnvironment environment(place_config());
  reset_to_a_place_onto(environment, target);
  DatasetActionOptions heuristic_only;
  heuristic_only.heuristic_probability = 1.0;
  heuristic_only.noise_stddev = 0.0;
  std::mt19937_64 rng(7);
  constexpr int kSamples = 2000;
  std::array<int, 4> quadrants{};
  double min_x = 1, max_x = -1, min_y = 1, max_y = -1;
  const sim::Action first = dataset_action(sim::Skill::kPlace, environment.scene().snapshot,
                                           environment.arguments(), rng, heuristic_only);
  for (int i = 0; i < kSamples; ++i) {
    const sim::Action a = dataset_action(sim::Skill::kPlace, environment.scene().snapshot,
                                         environment.arguments(), rng, heuristic_only);
    ++quadrants[(a[0] > 0 ? 1 : 0) + (a[1] > 0 ? 2 : 0)];
    min_x = std::min(min_x, a[0]);
    max_x = std::max(max_x, a[0]);
    min_y = std::min(min_y, a[1]);
    max_y = std::max(max_y, a[1]);
    EXPECT_EQ(a[2], first[2]) << "the height is the heuristic's, the one that meets the surface";
  }
  for (int q : quadrants) EXPECT_GT(q, kSamples / 5) << "onto " << target;
  EXPECT_LT(min_x, -0.95);
  EXPECT_GT(max_x, 0.95);
  EXPECT_LT(min_y, -0.95);
  EXPECT_GT(max_y, 0.95);
}

TEST(DatasetAction, PlacePositionsCoverTheRacksWholeTop) { expect_positions_cover_the_whole_top("rack"); }

TEST(DatasetAction, PlacePositionsCoverTheTablesReachableBand) { expect_positions_cover_the_whole_top("table"); }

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
