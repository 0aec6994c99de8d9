// Planning time of the first full plan with the shipped library, in-process (reference §7's "planning
// time": the wall time of one plan() call), on the evaluation tasks' own scenes.
//
//   install/stap_apps/lib/stap_apps/bench_planning [--benchmark_filter=...]
//
// Arguments: the task (0 hook_reach_1 and 1 constrained_packing_1, 4 steps; 2 constrained_packing_3 and
// 3 rearrangement_push_3, 8 steps), the method (0 policy_cem, 1 ensemble_policy_cem: the uncertainty filter over
// the ensemble std, 2 greedy) and the rollout threads. Each iteration plans the next of 8 prepared scenes
// (instances 0–7) with the cpu preset; the time per iteration is the time per plan. Counter: mean predicted
// success of the plans.

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "stap_planning/planner_presets.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/simulator_task.hpp"

namespace {

namespace planning = stap::planning;

const std::vector<std::string> kTasks{"hook_reach_1", "constrained_packing_1", "constrained_packing_3",
                                      "rearrangement_push_3"};
const std::vector<std::string> kMethods{"policy_cem", "ensemble_policy_cem", "greedy"};
constexpr int kScenes = 8;

const stap::nn::SkillLibrary& library() {
  static const std::unique_ptr<stap::nn::SkillLibrary> l = [] {
    stap::nn::SkillLibraryOptions o;
    o.uncertainty = stap::nn::LibraryUncertainty::kEnsemble;
    const char* dir = std::getenv("STAP_MODELS_DIR");
    return stap::nn::SkillLibrary::load(dir != nullptr ? dir : "models", o);
  }();
  return *l;
}

const std::vector<stap::sim::GeneratedScene>& scenes(int task) {
  static std::vector<std::vector<stap::sim::GeneratedScene>> cache(kTasks.size());
  if (cache[static_cast<std::size_t>(task)].empty()) {
    stap::sim::SceneGenerator generator(stap::sim::load_task(kTasks[static_cast<std::size_t>(task)]));
    for (int i = 0; i < kScenes; ++i) cache[static_cast<std::size_t>(task)].push_back(generator.generate(i));
  }
  return cache[static_cast<std::size_t>(task)];
}

void BM_FirstPlan(benchmark::State& state) {
  const int task = static_cast<int>(state.range(0));
  const std::string& method = kMethods[static_cast<std::size_t>(state.range(1))];
  stap::nn::ThreadPool pool(static_cast<int>(state.range(2)));
  planning::LibrarySkillModels models(library(), &pool);
  const planning::PlannerPreset preset = planning::load_planner_preset("cpu");
  std::unique_ptr<planning::Planner> planner = planning::make_planner(method, preset, models);
  std::vector<planning::PlanningProblem> problems;
  for (const stap::sim::GeneratedScene& scene : scenes(task)) {
    problems.push_back(
        planning::make_planning_problem(scene.snapshot, stap::sim::skeleton_steps(scene.skeleton), models));
  }
  double predicted = 0.0;
  std::int64_t plans = 0;
  for (auto _ : state) {
    const auto& problem = problems[static_cast<std::size_t>(plans % kScenes)];
    const planning::PlanResult r = planner->plan(problem, {}, static_cast<std::uint64_t>(plans));
    predicted += r.predicted_success;
    ++plans;
  }
  state.counters["predicted_success"] = predicted / static_cast<double>(plans);
  state.SetLabel(kTasks[static_cast<std::size_t>(task)] + " " + method + " (" +
                 std::to_string(problems.front().horizon()) + " steps)");
}

}  // namespace

BENCHMARK(BM_FirstPlan)
    ->ArgNames({"task", "method", "threads"})
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}, {1, 2}})
    ->Args({0, 2, 1})
    ->Args({2, 2, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

BENCHMARK_MAIN();
