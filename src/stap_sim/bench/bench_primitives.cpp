// Primitive executions per second on one core, per primitive, with heuristic actions, in the training
// configuration (SimulationConfig defaults: its time step, iterations, settle checks and link geometry).
//
//   /path/to/install/lib/stap_sim/bench_primitives [--benchmark_filter=...]
//
// The arguments of each benchmark are the physics rate in Hz (120 is the default configuration, 240 the
// paper-era rate, everything else unchanged) and the free-space planner (1: "ompl", the default, transit
// planning around obstacles; 0: "straight_line", the straight joint-space moves alone) for comparison. Each iteration restores one of 32 prepared
// snapshots (canonical scene, with the box or hook already in hand where the primitive needs it) and executes
// the primitive with its pure heuristic action; only restore + execute are timed. Counters: success rate,
// physics steps and simulated seconds per execution.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "stap_sim/heuristics.hpp"
#include "stap_sim/scene.hpp"
#include "stap_sim/simulator.hpp"

namespace {

using stap::sim::Action;
using stap::sim::PrimitiveCall;
using stap::sim::SimulationConfig;
using stap::sim::Simulator;
using stap::sim::Skill;

constexpr Action kBoxGrasp{0.0, 0.0, 0.0, -0.5};
constexpr Action kHandleGraspPull{-0.6, -0.9, 0.0, -0.5};
constexpr Action kHandleGraspPush{0.4, -0.9, 0.0, -0.5};
constexpr int kScenes = 32;

struct Prepared {
  stap::WorldSnapshot state;
  PrimitiveCall call;
};

enum class Case { kPick, kPlaceRack, kPlaceTable, kPull, kPush };

SimulationConfig config_for(int rate_hz, bool transit_planning) {
  SimulationConfig c;
  c.time_step = 1.0 / rate_hz;
  c.free_space_planner = transit_planning ? "ompl" : "straight_line";
  return c;
}

std::vector<Prepared> prepare(Case which, const SimulationConfig& config) {
  Simulator sim(config);
  std::vector<Prepared> out;
  std::mt19937_64 action_rng(99);
  for (int seed = 0; static_cast<int>(out.size()) < kScenes && seed < 10 * kScenes; ++seed) {
    std::mt19937_64 rng(seed);
    Skill skill = Skill::kPick;
    std::vector<std::string> args;
    switch (which) {
      case Case::kPick:
        sim.reset(stap::sim::pick_scene(rng), seed);
        args = {"red_box", "table"};
        break;
      case Case::kPlaceRack:
      case Case::kPlaceTable:
        sim.reset(stap::sim::place_scene(rng), seed);
        if (!sim.execute({"pick", {"red_box", "table"}, kBoxGrasp}).success()) continue;
        skill = Skill::kPlace;
        args = {"red_box", which == Case::kPlaceRack ? "rack" : "table"};
        break;
      case Case::kPull:
        sim.reset(stap::sim::pull_scene(rng), seed);
        if (!sim.execute({"pick", {"hook", "table"}, kHandleGraspPull}).success()) continue;
        skill = Skill::kPull;
        args = {"red_box", "hook"};
        break;
      case Case::kPush:
        sim.reset(stap::sim::push_scene(rng), seed);
        if (!sim.execute({"pick", {"hook", "table"}, kHandleGraspPush}).success()) continue;
        skill = Skill::kPush;
        args = {"red_box", "hook", "rack"};
        break;
    }
    const stap::WorldSnapshot state = sim.snapshot();
    const Action a = stap::sim::heuristic_action(skill, state, args, action_rng);
    out.push_back({state, PrimitiveCall{to_string(skill), args, a}});
  }
  return out;
}

void run(benchmark::State& state, Case which) {
  const SimulationConfig config = config_for(static_cast<int>(state.range(0)), state.range(1) != 0);
  const std::vector<Prepared> pool = prepare(which, config);
  if (pool.empty()) {
    state.SkipWithError("no scene could be prepared");
    return;
  }
  Simulator sim(config);
  std::size_t next = 0;
  long executions = 0, successes = 0, steps = 0;
  double simulated = 0.0;
  for (auto _ : state) {
    const Prepared& p = pool[next];
    next = (next + 1) % pool.size();
    sim.restore(p.state);
    const stap::sim::PrimitiveResult r = sim.execute(p.call);
    benchmark::DoNotOptimize(r.reward);
    ++executions;
    successes += r.success() ? 1 : 0;
    steps += r.steps;
    simulated += r.simulated_time;
  }
  state.SetItemsProcessed(executions);
  state.counters["success"] = static_cast<double>(successes) / static_cast<double>(executions);
  state.counters["steps"] = static_cast<double>(steps) / static_cast<double>(executions);
  state.counters["sim_s"] = simulated / static_cast<double>(executions);
  state.SetLabel(state.range(1) != 0 ? "ompl" : "straight_line");
}

void BM_Pick(benchmark::State& s) { run(s, Case::kPick); }
void BM_PlaceRack(benchmark::State& s) { run(s, Case::kPlaceRack); }
void BM_PlaceTable(benchmark::State& s) { run(s, Case::kPlaceTable); }
void BM_Pull(benchmark::State& s) { run(s, Case::kPull); }
void BM_Push(benchmark::State& s) { run(s, Case::kPush); }

BENCHMARK(BM_Pick)->Args({120, 1})->Args({240, 1})->Args({120, 0})->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PlaceRack)->Args({120, 1})->Args({240, 1})->Args({120, 0})->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PlaceTable)->Args({120, 1})->Args({240, 1})->Args({120, 0})->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Pull)->Args({120, 1})->Args({240, 1})->Args({120, 0})->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Push)->Args({120, 1})->Args({240, 1})->Args({120, 0})->Unit(benchmark::kMillisecond)->MinTime(1.0);

std::string describe(const SimulationConfig& c) {
  char buffer[512];
  std::string links;
  for (int l : c.collision_links) links += (links.empty() ? "" : ",") + std::to_string(l);
  std::snprintf(buffer, sizeof(buffer),
                "time_step 1/%.0f s (argument overrides), free-space planner %s (argument overrides), %d QuickStep iterations, space %s, skip_sleeping_pairs %s, "
                "settle %.3f m/s & %.2f rad/s for %d steps (timeout %.1f s), arm links {%s} + hand + pads, "
                "hand %.2f m/s, drag %.2f m/s, joints %.2f rad/s",
                1.0 / c.time_step, c.free_space_planner.c_str(), c.solver_iterations, c.space.c_str(), c.skip_sleeping_pairs ? "on" : "off",
                c.settle_linear, c.settle_angular, c.settle_steps, c.settle_timeout, links.c_str(), c.hand_speed,
                c.drag_speed, c.joint_speed);
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::AddCustomContext("training_config", describe(SimulationConfig{}));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
