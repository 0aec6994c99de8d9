// Determinism, snapshot/restore round trips and input validation of the Simulator facade.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "stap_sim/action_scaling.hpp"
#include "stap_sim/heuristics.hpp"
#include "stap_sim/scene.hpp"
#include "stap_sim/simulator.hpp"

namespace stap::sim {
namespace {

constexpr Action kBoxGrasp{0.0, 0.0, 0.0, -0.5};
constexpr Action kHandleGraspPull{-0.6, -0.9, 0.0, -0.5};

/// Runs pick, then a noisy place, and returns the final snapshot.
WorldSnapshot pick_and_place(Simulator& sim, std::uint64_t seed) {
  std::mt19937_64 scene_rng(seed);
  sim.reset(place_scene(scene_rng), seed);
  std::mt19937_64 rng(seed + 100);
  sim.execute({"pick", {"red_box", "table"}, sample_action(Skill::kPick, sim.snapshot(), {"red_box", "table"}, rng)});
  sim.execute({"place", {"red_box", "rack"}, sample_action(Skill::kPlace, sim.snapshot(), {"red_box", "rack"}, rng)});
  return sim.snapshot();
}

TEST(SimulatorState, SameSeedAndActionsGiveBitIdenticalSnapshots) {
  Simulator a, b;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const WorldSnapshot first = pick_and_place(a, seed);
    const WorldSnapshot second = pick_and_place(b, seed);
    const WorldSnapshot again = pick_and_place(a, seed);
    EXPECT_TRUE(first == second) << "two simulators, seed " << seed;
    EXPECT_TRUE(first == again) << "same simulator, seed " << seed;
  }
}

TEST(SimulatorState, PullIsDeterministic) {
  Simulator a, b;
  for (Simulator* sim : {&a, &b}) {
    std::mt19937_64 scene_rng(9);
    sim->reset(pull_scene(scene_rng), 9);
    ASSERT_TRUE(sim->execute({"pick", {"hook", "table"}, kHandleGraspPull}).success());
    std::mt19937_64 rng(5);
    sim->execute({"pull", {"red_box", "hook"}, sample_action(Skill::kPull, sim->snapshot(), {"red_box", "hook"}, rng)});
  }
  EXPECT_TRUE(a.snapshot() == b.snapshot());
}

TEST(SimulatorState, RestoreOfASnapshotGivesTheSameNextOutcome) {
  Simulator sim;
  std::mt19937_64 scene_rng(4);
  sim.reset(place_scene(scene_rng), 4);
  ASSERT_TRUE(sim.execute({"pick", {"red_box", "table"}, kBoxGrasp}).success());
  const WorldSnapshot holding = sim.snapshot();
  EXPECT_TRUE(holding.holding());
  std::mt19937_64 rng(11);
  const Action place = sample_action(Skill::kPlace, holding, {"red_box", "rack"}, rng);

  const PrimitiveResult continued = sim.execute({"place", {"red_box", "rack"}, place});
  sim.restore(holding);
  EXPECT_TRUE(sim.snapshot() == holding);
  const PrimitiveResult restored = sim.execute({"place", {"red_box", "rack"}, place});
  EXPECT_EQ(continued.failure, restored.failure);
  EXPECT_EQ(continued.steps, restored.steps);
  EXPECT_TRUE(continued.state == restored.state);

  // A fresh simulator with the same seed, restored from the same snapshot, agrees bit for bit too.
  Simulator other;
  other.set_seed(sim.seed());
  other.restore(holding);
  const PrimitiveResult elsewhere = other.execute({"place", {"red_box", "rack"}, place});
  EXPECT_TRUE(continued.state == elsewhere.state);
}

TEST(SimulatorState, RestoreFromAnObservationPutsTheArmHomeWithNothingHeld) {
  Simulator sim;
  std::mt19937_64 scene_rng(2);
  sim.reset(pick_scene(scene_rng), 2);
  ASSERT_TRUE(sim.execute({"pick", {"red_box", "table"}, kBoxGrasp}).success());
  const WorldSnapshot holding = sim.snapshot();
  const Observation obs = holding.observation();
  sim.restore(obs);
  const WorldSnapshot s = sim.snapshot();
  EXPECT_FALSE(s.holding());
  EXPECT_EQ(s.arm_joints, kHomeArmJoints);
  EXPECT_DOUBLE_EQ(s.gripper_opening, kGripperOpenOpening);
  ASSERT_EQ(s.objects.size(), holding.objects.size());
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    EXPECT_EQ(s.objects[i].name, holding.objects[i].name);
    EXPECT_EQ(s.objects[i].kind, holding.objects[i].kind);
    EXPECT_TRUE(approx_equal(s.objects[i].state, holding.objects[i].state, 1e-12, 1e-9));
  }
  // With the box now "floating" where the hand held it, a settle drops it onto the table.
  sim.settle(1.0);
  EXPECT_LT(sim.snapshot().find_object("red_box")->state.pose.position.z(), 0.3);
}

TEST(SimulatorState, MalformedCallsThrowTypedExceptions) {
  Simulator sim;
  EXPECT_THROW(sim.execute({"pick", {"red_box", "table"}, kBoxGrasp}), FailedPreconditionError);
  std::mt19937_64 scene_rng(0);
  sim.reset(pick_scene(scene_rng), 0);
  EXPECT_THROW(sim.execute({"grab", {"red_box", "table"}, kBoxGrasp}), InvalidPrimitiveCallError);
  EXPECT_THROW(sim.execute({"pick", {"red_box"}, kBoxGrasp}), InvalidPrimitiveCallError);
  EXPECT_THROW(sim.execute({"pick", {"red_box", "table", "blue_box"}, kBoxGrasp}), InvalidPrimitiveCallError);
  EXPECT_THROW(sim.execute({"pick", {"green_box", "table"}, kBoxGrasp}), NotFoundError);
  EXPECT_THROW(sim.execute({"pick", {"red_box", "red_box"}, kBoxGrasp}), InvalidPrimitiveCallError);
  EXPECT_THROW(sim.execute({"pick", {"table", "red_box"}, kBoxGrasp}), InvalidPrimitiveCallError);
  EXPECT_THROW(sim.execute({"pick", {"red_box", "table"}, {1.5, 0, 0, 0}}), InvalidPrimitiveCallError);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sim.execute({"pick", {"red_box", "table"}, {0, nan, 0, 0}}), InvalidPrimitiveCallError);
  EXPECT_THROW(sim.execute({"pull", {"red_box", "blue_box"}, kBoxGrasp}), InvalidPrimitiveCallError);
  // All of them are std::invalid_argument for callers that catch broadly, and none changed the world.
  EXPECT_THROW(sim.execute({"push", {"red_box"}, kBoxGrasp}), std::invalid_argument);
  EXPECT_FALSE(sim.snapshot().holding());
}

TEST(SimulatorState, InvalidScenesAreRejected) {
  Simulator sim;
  const Eigen::Vector3d size = default_box_size("red_box");
  EXPECT_THROW(sim.reset({make_box("red_box", size, 0.5, 0, 0)}, 0), InvalidSceneError);  // no table
  EXPECT_THROW(sim.reset({make_table(), make_box("a", size, 0.5, 0, 0), make_box("a", size, 0.6, 0, 0)}, 0),
               InvalidSceneError);
  std::vector<SceneObject> many{make_table()};
  for (int i = 0; i < 7; ++i) many.push_back(make_box("b" + std::to_string(i), size, 0.4 + 0.06 * i, 0, 0));
  EXPECT_THROW(sim.reset(many, 0), InvalidSceneError);
  SceneObject bad = make_box("red_box", size, 0.5, 0, 0);
  bad.state.pose.position.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(sim.reset({make_table(), bad}, 0), InvalidSceneError);
}

TEST(SimulatorState, EveryCollisionSpaceGivesTheSameOutcome) {
  for (const char* space : {"simple", "quadtree", "hash"}) {
    SimulationConfig config;
    config.space = space;
    Simulator sim(config);
    std::mt19937_64 scene_rng(6);
    sim.reset(place_scene(scene_rng), 6);
    EXPECT_TRUE(sim.execute({"pick", {"red_box", "table"}, kBoxGrasp}).success()) << space;
    std::mt19937_64 rng(3);
    const Action a = heuristic_action(Skill::kPlace, sim.snapshot(), {"red_box", "rack"}, rng);
    const PrimitiveResult r = sim.execute({"place", {"red_box", "rack"}, a});
    EXPECT_TRUE(r.success()) << space << ": " << r.message;
  }
}

TEST(ActionScaling, RoundTripsAndMatchesTheReferenceRanges) {
  for (Skill skill : {Skill::kPick, Skill::kPlace, Skill::kPull, Skill::kPush}) {
    const Action a{-1.0, -0.25, 0.5, 1.0};
    const Action back = normalize_action(skill, scale_action(skill, a));
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(back[i], a[i], 1e-12);
  }
  const auto pick_low = scale_action(Skill::kPick, {-1, -1, -1, -1});
  EXPECT_DOUBLE_EQ(pick_low[0], -0.2);
  EXPECT_DOUBLE_EQ(pick_low[3], -M_PI / 4);
  const auto push_high = scale_action(Skill::kPush, {1, 1, 1, 1});
  EXPECT_DOUBLE_EQ(push_high[0], -0.2);
  EXPECT_DOUBLE_EQ(push_high[1], 0.4);
  EXPECT_FALSE(is_valid_action({0, 0, 0, 1.0000001}));
}

TEST(Heuristics, SamplerMixesHeuristicAndUniformActions) {
  Simulator sim;
  std::mt19937_64 scene_rng(0);
  sim.reset(pick_scene(scene_rng), 0);
  std::mt19937_64 rng(1);
  const Action h = heuristic_action(Skill::kPick, sim.snapshot(), {"red_box", "table"}, rng);
  EXPECT_EQ(h, (Action{0.0, 0.0, 0.0, -0.5}));
  int near = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Action a = sample_action(Skill::kPick, sim.snapshot(), {"red_box", "table"}, rng);
    EXPECT_TRUE(is_valid_action(a));
    double d = 0.0;
    for (int k = 0; k < 4; ++k) d = std::max(d, std::abs(a[k] - h[k]));
    if (d < 0.25) ++near;  // 5σ of the N(0, 0.05) noise
  }
  // 0.9 heuristic + a few uniform draws that land near by chance (≈ 0.1 · 0.25⁴).
  EXPECT_NEAR(static_cast<double>(near) / n, 0.9, 0.03);
}

TEST(SimulationConfigTest, PaperEraPresetAndValidation) {
  const SimulationConfig paper = SimulationConfig::paper_era();
  EXPECT_DOUBLE_EQ(paper.time_step, 1.0 / 240.0);
  EXPECT_DOUBLE_EQ(paper.aabb_epsilon, 0.01);
  EXPECT_TRUE(paper.pull_push_allow_collisions);
  EXPECT_EQ(paper.box_sizes, "paper");
  EXPECT_NO_THROW(paper.validate());
  SimulationConfig bad;
  bad.time_step = 0.5;
  EXPECT_THROW(bad.validate(), InvalidArgumentError);
  bad = SimulationConfig{};
  bad.space = "octree";
  EXPECT_THROW(Simulator{bad}, InvalidArgumentError);
  EXPECT_EQ(default_box_size("red_box", "paper"), Eigen::Vector3d(0.08, 0.055, 0.08));
}

}  // namespace
}  // namespace stap::sim
