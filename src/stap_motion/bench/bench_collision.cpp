// Cost of the collision queries transit planning spends its time in, in a tabletop scene (table, two boxes,
// the rack, the hook): one configuration check (free and colliding), the same with a hook in hand, the
// signed distance to the nearest obstacle, and one straight-segment motion check at 5 mm.
// Run: install/stap_motion/lib/stap_motion/bench_collision

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "../test/scene_fixtures.hpp"
#include "stap_motion/collision_checker.hpp"
#include "stap_motion/transit_planner.hpp"

namespace {

using namespace stap::motion;
using namespace stap::motion::testing;

std::vector<stap::SceneObject> scene() {
  return {table(), box("red_box", {0.05, 0.05, 0.07}, 0.5, 0.1), box("blue_box", {0.05, 0.05, 0.1}, 0.45, -0.1),
          rack(0.44, -0.33, M_PI / 2), hook(0.6, 0.25)};
}

// Random configurations split by outcome, so each benchmark measures one kind of answer.
std::vector<JointVector> configurations(CollisionChecker& checker, bool colliding, int count) {
  const PandaModel& model = checker.model();
  std::mt19937_64 rng(5);
  std::vector<JointVector> out;
  while (static_cast<int>(out.size()) < count) {
    JointVector q;
    for (int j = 0; j < 7; ++j) {
      q[j] = std::uniform_real_distribution<double>(model.limits().lower[j], model.limits().upper[j])(rng);
    }
    if (checker.in_collision(q) == colliding) out.push_back(q);
  }
  return out;
}

void BM_CheckFree(benchmark::State& state) {
  CollisionChecker checker(PandaModel(), scene());
  const auto qs = configurations(checker, false, 256);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(checker.in_collision(qs[i++ % qs.size()]));
}
BENCHMARK(BM_CheckFree);

void BM_CheckColliding(benchmark::State& state) {
  CollisionChecker checker(PandaModel(), scene());
  const auto qs = configurations(checker, true, 256);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(checker.in_collision(qs[i++ % qs.size()]));
}
BENCHMARK(BM_CheckColliding);

void BM_CheckFreeHoldingHook(benchmark::State& state) {
  auto objects = scene();
  CollisionChecker checker(PandaModel(), objects);
  AttachedObject held{objects.back(), Eigen::Isometry3d::Identity()};
  held.object_in_end_effector.translation() = Eigen::Vector3d(0.15, 0.09, 0.0);
  checker.attach(held);
  const auto qs = configurations(checker, false, 256);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(checker.in_collision(qs[i++ % qs.size()]));
}
BENCHMARK(BM_CheckFreeHoldingHook);

void BM_SignedDistance(benchmark::State& state) {
  CollisionChecker checker(PandaModel(), scene());
  const auto qs = configurations(checker, false, 64);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(checker.signed_distance(qs[i++ % qs.size()]).distance);
}
BENCHMARK(BM_SignedDistance)->Unit(benchmark::kMicrosecond);

void BM_StraightSegment5mm(benchmark::State& state) {
  // Home to a pre-grasp pose 0.3 m away: the typical free-space move of a primitive.
  CollisionChecker checker(PandaModel(), scene());
  const TransitPlanner planner;
  const auto goals = planner.goal_configurations(checker, PandaModel::home(), top_down(0.5, 0.1, 0.4));
  if (goals.empty()) {
    state.SkipWithError("no goal");
    return;
  }
  long checks = 0;
  for (auto _ : state) {
    const auto before = checker.checks();
    benchmark::DoNotOptimize(planner.segment_free(checker, PandaModel::home(), goals.front()));
    checks += checker.checks() - before;
  }
  state.counters["checks"] = static_cast<double>(checks) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_StraightSegment5mm)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
