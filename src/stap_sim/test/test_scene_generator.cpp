// Scene generation: every shipped task and training distribution gives scenes whose predicates hold (checked
// by the independent evaluator of predicates.hpp plus direct physical checks), deterministically per seed;
// an unsatisfiable task fails with a clear error.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"

namespace stap::sim {
namespace {

TaskSpec task(const std::string& name) { return load_task(name, source_tasks_dir()); }

// Checks a generated scene without the generator's own code: the evaluator on every predicate, plus the
// physical state read off the snapshot.
void check_scene(const TaskSpec& spec, const GeneratedScene& s) {
  SCOPED_TRACE(spec.name + " seed " + std::to_string(s.seed));
  ASSERT_GE(s.variant, 0);
  ASSERT_LT(s.variant, static_cast<int>(spec.variants.size()));
  const TaskVariant& v = spec.variants[s.variant];
  EXPECT_EQ(s.skeleton, v.skeleton);
  ASSERT_LE(s.objects.size(), 7u);
  EXPECT_EQ(s.objects, s.snapshot.objects);
  // Every predicate of the variant whose objects are present is in the scene's state, and holds.
  std::set<std::string> present;
  for (const SceneObject& o : s.objects) present.insert(o.name);
  std::size_t kept = 0;
  for (const Predicate& p : v.initial_state) {
    kept += std::all_of(p.args.begin(), p.args.end(), [&](const std::string& a) { return present.count(a) > 0; });
  }
  EXPECT_EQ(s.initial_state.size(), kept);
  for (const SkeletonAction& a : s.skeleton) {
    for (const std::string& arg : a.args) EXPECT_TRUE(present.count(arg)) << a.to_string();
  }
  const PredicateContext context = predicate_context(s);
  for (const auto& [p, why] : unsatisfied(s.initial_state, s.objects, context)) {
    ADD_FAILURE() << p.to_string() << " is false: " << why;
  }
  // Physical sanity: objects over the table (or the rack, which overhangs its far edge by 3 cm when beyond
  // the workspace) and above its top; the held object rides in the hand.
  for (const SceneObject& o : s.objects) {
    if (o.kind == ObjectKind::kTable || o.name == s.snapshot.held_object) continue;
    const Eigen::Vector3d& p = o.state.pose.position;
    EXPECT_GT(p.z(), 0.0) << o.name;
    EXPECT_TRUE(p.x() > -0.3 && p.x() < 0.93 && std::abs(p.y()) < 0.45) << o.name << " at " << p.transpose();
  }
  bool expects_held = false;
  for (const Predicate& p : s.initial_state) {
    if (p.name == "inhand") {
      expects_held = true;
      EXPECT_EQ(s.snapshot.held_object, p.args[0]);
    }
  }
  if (expects_held) {
    const SceneObject* held = s.snapshot.find_object(s.snapshot.held_object);
    ASSERT_NE(held, nullptr);
    const Eigen::Isometry3d expected = s.snapshot.end_effector.isometry() * s.snapshot.grasp_transform.isometry();
    EXPECT_LT((expected.translation() - held->state.pose.position).norm(), 1e-6);
    EXPECT_GT(held->state.pose.position.z(), 0.25);  // lifted clear of the table at the start pose
  } else {
    EXPECT_FALSE(s.snapshot.holding());
  }
  EXPECT_GE(s.attempts, 1);
  EXPECT_EQ(s.stats.attempts, s.attempts);
  EXPECT_EQ(s.stats.rejections, s.attempts - 1);
}

// Seeds per task: 200 for every task and training distribution (about 3 s on one core in Release).
constexpr int kSeeds = 200;

class EveryTask : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTask, ScenesSatisfyTheirPredicates) {
  const TaskSpec spec = task(GetParam());
  SceneGenerator generator(spec);
  GenerationStats stats;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const GeneratedScene scene = generator.generate(static_cast<std::uint64_t>(seed));
    check_scene(spec, scene);
    stats.merge(scene.stats);
    if (HasFailure()) break;
  }
  RecordProperty("attempts", static_cast<int>(stats.attempts));
  RecordProperty("rejections", static_cast<int>(stats.rejections));
}

INSTANTIATE_TEST_SUITE_P(Tasks, EveryTask,
                         ::testing::Values("hook_reach_1", "hook_reach_2", "hook_reach_3", "constrained_packing_1",
                                           "constrained_packing_2", "constrained_packing_3", "rearrangement_push_1",
                                           "rearrangement_push_2", "rearrangement_push_3", "train_pick", "train_place",
                                           "train_pull", "train_push"));

TEST(SceneGenerator, SameSeedSameScene) {
  for (const char* name : {"hook_reach_3", "train_place", "rearrangement_push_2"}) {
    SceneGenerator a(task(name)), b(task(name));
    const GeneratedScene first = a.generate(17);
    a.generate(3);  // no hidden state between calls
    const GeneratedScene again = a.generate(17);
    const GeneratedScene other = b.generate(17);
    EXPECT_EQ(first.snapshot, again.snapshot) << name;
    EXPECT_EQ(first.snapshot, other.snapshot) << name;
    EXPECT_EQ(first.catalogue, other.catalogue) << name;
    EXPECT_EQ(first.variant, other.variant) << name;
    EXPECT_EQ(first.attempts, other.attempts) << name;
    EXPECT_NE(first.snapshot, a.generate(18).snapshot) << name;
  }
}

TEST(SceneGenerator, SnapshotRestoresIntoAFreshSimulator) {
  SceneGenerator generator(task("train_pull"));
  const GeneratedScene scene = generator.generate(5);
  Simulator sim;
  sim.restore(scene.snapshot);
  EXPECT_EQ(sim.snapshot(), scene.snapshot);
  sim.settle(0.2);  // already at rest: nothing moves
  EXPECT_TRUE(approx_equal(sim.snapshot(), scene.snapshot, 2e-3, 2e-2));
}

TEST(SceneGenerator, TrainingDistributionsFollowTheirWeightsAndCounts) {
  SceneGenerator place(task("train_place"));
  std::map<int, int> variants;
  std::map<int, int> box_counts;
  const int n = 400;
  for (int seed = 0; seed < n; ++seed) {
    const GeneratedScene s = place.generate(static_cast<std::uint64_t>(1000 + seed));
    ++variants[s.variant];
    int boxes = 0;
    for (const SceneObject& o : s.objects) boxes += o.kind == ObjectKind::kBox;
    ++box_counts[boxes];
    // The place variants' required box is present; the hook always is (it appears in every initial state).
    EXPECT_TRUE(s.catalogue.count("hook"));
    if (s.variant == 0) {
      EXPECT_TRUE(s.catalogue.count("table_box_1"));
    }
    if (s.variant == 1) {
      EXPECT_TRUE(s.catalogue.count("rack_box_1"));
    }
  }
  EXPECT_NEAR(variants[0] / double(n), 0.333, 0.07);
  EXPECT_NEAR(variants[1] / double(n), 0.333, 0.07);
  EXPECT_NEAR(variants[2] / double(n), 0.167, 0.06);
  EXPECT_NEAR(variants[3] / double(n), 0.167, 0.06);
  // Between 0 (hook variants) and 4 boxes, every count drawn.
  for (int k = 0; k <= 4; ++k) EXPECT_GT(box_counts[k], 0) << k << " boxes";
  EXPECT_EQ(box_counts.rbegin()->first, 4);

  // The rack stands at either reference position when no zone is given (pick), beyond for push.
  SceneGenerator pick(task("train_pick")), push(task("train_push"));
  int beyond = 0;
  for (int seed = 0; seed < 100; ++seed) {
    const GeneratedScene s = pick.generate(static_cast<std::uint64_t>(seed));
    beyond += s.snapshot.find_object("rack")->state.pose.position.x() > 0.7;
    const GeneratedScene p = push.generate(static_cast<std::uint64_t>(seed));
    EXPECT_GT(p.snapshot.find_object("rack")->state.pose.position.x(), 0.7);
    EXPECT_TRUE(p.catalogue.count("table_box_1"));
  }
  EXPECT_GT(beyond, 25);
  EXPECT_LT(beyond, 75);
}

TEST(SceneGenerator, RandomRobotStartAndHome) {
  SceneGenerator random(task("hook_reach_1"));
  SceneGeneratorOptions home_options;
  home_options.random_robot_start = false;
  SceneGenerator home(task("hook_reach_1"), home_options);
  std::set<double> xs;
  for (int seed = 0; seed < 10; ++seed) {
    const GeneratedScene s = random.generate(static_cast<std::uint64_t>(seed));
    const Eigen::Vector3d ee = s.snapshot.end_effector.position;
    EXPECT_NEAR(ee.z(), 0.4, 1e-3);
    EXPECT_LT(std::hypot(ee.x(), ee.y()), 0.7 + 1e-3);
    EXPECT_GT(ee.x(), 0.28 - 1e-3);
    xs.insert(ee.x());
    EXPECT_EQ(home.generate(static_cast<std::uint64_t>(seed)).snapshot.arm_joints, kHomeArmJoints);
  }
  EXPECT_GT(xs.size(), 5u);
}

TEST(SceneGenerator, GeometricModeWithoutSettling) {
  SceneGeneratorOptions options;
  options.settle = false;
  for (const char* name : {"rearrangement_push_3", "train_pick"}) {
    const TaskSpec spec = task(name);
    SceneGenerator generator(spec, options);
    for (int seed = 0; seed < 50; ++seed) check_scene(spec, generator.generate(static_cast<std::uint64_t>(seed)));
  }
}

TEST(SceneGenerator, TippableAndUnder) {
  const TaskSpec spec = parse_task_spec(R"(name: tip_and_under
objects: [table, rack, red_box, blue_box]
skeleton: [pick(red_box, table)]
initial_state: [on(rack, table), poslimit(rack), beyondworkspace(rack), aligned(rack),
                on(red_box, table), inworkspace(red_box), tippable(red_box), free(red_box),
                on(blue_box, table), under(blue_box, rack)]
)");
  SceneGenerator generator(spec);
  int tipped = 0;
  const int n = 200;
  for (int seed = 0; seed < n; ++seed) {
    const GeneratedScene s = generator.generate(static_cast<std::uint64_t>(seed));
    check_scene(spec, s);
    tipped += !is_upright(*s.snapshot.find_object("red_box"));
    if (HasFailure()) break;
  }
  EXPECT_GT(tipped, 0.03 * n);
  EXPECT_LT(tipped, 0.2 * n);
}

TEST(SceneGenerator, UnsatisfiablePredicatesFailWithAClearError) {
  // A box that must be both under the rack and free (free forbids being under a rack).
  const TaskSpec spec = parse_task_spec(R"(name: impossible
objects: [table, rack, blue_box]
skeleton: [pick(blue_box, table)]
initial_state: [on(rack, table), poslimit(rack), inworkspace(rack), aligned(rack),
                on(blue_box, table), under(blue_box, rack), free(blue_box)]
)");
  SceneGeneratorOptions options;
  options.max_attempts = 20;
  SceneGenerator generator(spec, options);
  try {
    generator.generate(4);
    FAIL() << "no error";
  } catch (const SceneGenerationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("task 'impossible', seed 4"), std::string::npos) << m;
    EXPECT_NE(m.find("after 20 attempts"), std::string::npos) << m;
    EXPECT_NE(m.find("free(blue_box) in 20 attempts"), std::string::npos) << m;
    EXPECT_NE(m.find("blue_box is under rack"), std::string::npos) << m;
    EXPECT_EQ(e.stats().attempts, 20);
    EXPECT_EQ(e.stats().rejections, 20);
    EXPECT_EQ(e.stats().by_predicate().at("free"), 20);
  }
  // An empty sampling region (in front of a rack that stands at the workspace's near edge) is named too.
  const TaskSpec no_room = parse_task_spec(R"(name: no_room
objects: [table, rack, blue_box]
skeleton: [pick(blue_box, table)]
initial_state: [on(rack, table), poslimit(rack), inworkspace(rack), aligned(rack),
                on(blue_box, table), infront(blue_box, rack)]
)");
  SceneGenerator g2(no_room, options);
  try {
    g2.generate(0);
    FAIL() << "no error";
  } catch (const SceneGenerationError& e) {
    EXPECT_NE(std::string(e.what()).find("no_region(infront(blue_box, rack))"), std::string::npos) << e.what();
  }
}

TEST(SceneGenerator, OptionsAreValidated) {
  SceneGeneratorOptions options;
  options.max_attempts = 0;
  EXPECT_THROW(SceneGenerator(task("hook_reach_1"), options), InvalidArgumentError);
  options = {};
  options.box_sizes = "huge";
  EXPECT_THROW(SceneGenerator(task("hook_reach_1"), options), InvalidArgumentError);
  YAML::Node yaml = YAML::Load("{max_attempts: 7, random_robot_start: false}");
  SceneGeneratorOptions loaded;
  stap::config::load_config(yaml, loaded);
  EXPECT_EQ(loaded.max_attempts, 7);
  EXPECT_FALSE(loaded.random_robot_start);
  EXPECT_THROW(stap::config::load_config(YAML::Load("{max_atempts: 7}"), loaded), ConfigError);
  stap::config::load_config(YAML::Load("{predicates: {aabb_epsilon: 0.01}}"), loaded);
  EXPECT_EQ(loaded.predicates.aabb_epsilon, 0.01);
  // A hand-built task naming an undeclared object is refused up front.
  TaskSpec broken = task("hook_reach_1");
  broken.variants[0].initial_state.push_back(parse_predicate("free(green_box)"));
  EXPECT_THROW(SceneGenerator{broken}, InvalidArgumentError);
}

}  // namespace
}  // namespace stap::sim
