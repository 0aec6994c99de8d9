// Heuristic success rate per primitive on the canonical scenes (bench/README in stap_sim).
//
//   stap_sim_heuristic_rates [--episodes N] [--paper] [--time-step S] [--iterations K] [--noisy]
//                            [--drag-stiffness K]            (--help: defaults and ranges)
//
// Each episode draws a canonical scene (scene.hpp) from its own seed, resets, runs the setup primitive
// (Pick of the box or hook, with a fixed action) when the measured primitive needs something in hand, then
// runs the measured primitive with the pure heuristic action (default) or the reference training sampler
// (--noisy: p 0.9 heuristic + N(0, 0.05), p 0.1 uniform). Episodes whose setup fails are counted apart.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "stap_cli/this_build.hpp"
#include "stap_sim/heuristics.hpp"
#include "stap_sim/scene.hpp"
#include "stap_sim/simulator.hpp"

namespace {

using stap::sim::Action;
using stap::sim::PrimitiveCall;
using stap::sim::PrimitiveResult;
using stap::sim::SimulationConfig;
using stap::sim::Simulator;
using stap::sim::Skill;

struct Case {
  const char* label;
  Skill skill;
  std::vector<stap::SceneObject> (*scene)(std::mt19937_64&, const stap::sim::CanonicalSceneOptions&);
  std::vector<std::string> setup_arguments;  // Pick arguments, empty for none
  Action setup_action;
  std::vector<std::string> arguments;
};

// Grasp the hook's handle (y = −0.09, z = 0, θ = 0) 0.12 m behind the bbox centre for pulls (the box is far
// out) and 0.08 m in front of it for pushes (the box is close in; a grasp farther back would put the hand
// too close to the robot base).
constexpr Action kHandleGraspPull{-0.6, -0.9, 0.0, -0.5};
constexpr Action kHandleGraspPush{0.4, -0.9, 0.0, -0.5};
constexpr Action kBoxGrasp{0.0, 0.0, 0.0, -0.5};

}  // namespace

int measure(int episodes, bool noisy, const SimulationConfig& config) {
  const std::vector<Case> cases = {
      {"pick(red_box, table)", Skill::kPick, &stap::sim::pick_scene, {}, {}, {"red_box", "table"}},
      {"place(red_box, rack)", Skill::kPlace, &stap::sim::place_scene, {"red_box", "table"}, kBoxGrasp,
       {"red_box", "rack"}},
      {"place(red_box, table)", Skill::kPlace, &stap::sim::place_scene, {"red_box", "table"}, kBoxGrasp,
       {"red_box", "table"}},
      {"pull(red_box, hook)", Skill::kPull, &stap::sim::pull_scene, {"hook", "table"}, kHandleGraspPull,
       {"red_box", "hook"}},
      {"push(red_box, hook, rack)", Skill::kPush, &stap::sim::push_scene, {"hook", "table"}, kHandleGraspPush,
       {"red_box", "hook", "rack"}},
  };
  stap::sim::CanonicalSceneOptions options;
  options.box_sizes = config.box_sizes;
  std::printf("config: time_step %.6f s, %d iterations, space %s, hand %.2f m/s, drag %.2f m/s at %.0f N/m, %s boxes, %s\n",
              config.time_step, config.solver_iterations, config.space.c_str(), config.hand_speed,
              config.drag_speed, config.drag_stiffness, config.box_sizes.c_str(), noisy ? "training sampler (noisy)" : "pure heuristic");
  std::printf("%-28s %8s %8s %8s %10s %10s  failures\n", "primitive", "episodes", "setup_x", "success", "rate",
              "ms/exec");
  Simulator sim(config);
  for (const Case& c : cases) {
    int success = 0, setup_failed = 0, measured = 0;
    double wall = 0.0;
    std::map<std::string, int> failures;
    for (int e = 0; e < episodes; ++e) {
      std::mt19937_64 rng(1000003ull * static_cast<unsigned>(e) + 17);
      sim.reset(c.scene(rng, options), static_cast<std::uint64_t>(e));
      if (!c.setup_arguments.empty()) {
        const PrimitiveResult setup = sim.execute(PrimitiveCall{"pick", c.setup_arguments, c.setup_action});
        if (!setup.success()) {
          ++setup_failed;
          continue;
        }
      }
      const stap::WorldSnapshot state = sim.snapshot();
      const Action a = noisy ? stap::sim::sample_action(c.skill, state, c.arguments, rng)
                             : stap::sim::heuristic_action(c.skill, state, c.arguments, rng);
      const PrimitiveResult r = sim.execute(PrimitiveCall{to_string(c.skill), c.arguments, a});
      ++measured;
      wall += r.wall_time;
      if (r.success()) {
        ++success;
      } else {
        ++failures[to_string(r.failure)];
        if (std::getenv("STAP_SIM_VERBOSE") != nullptr) std::printf("  ep %d: %s\n", e, r.message.c_str());
      }
    }
    std::string why;
    for (const auto& [reason, count] : failures) why += reason + " " + std::to_string(count) + "  ";
    std::printf("%-28s %8d %8d %8d %10.3f %10.3f  %s\n", c.label, measured, setup_failed, success,
                measured > 0 ? static_cast<double>(success) / measured : 0.0,
                measured > 0 ? 1e3 * wall / measured : 0.0, why.c_str());
  }
  return 0;
}

int main(int argc, char** argv) {
  int episodes = 1000;
  bool noisy = false, paper = false;
  SimulationConfig config;
  stap::cli::Program program("stap_sim_heuristic_rates",
                             "Heuristic success rate per primitive on the canonical scenes.", STAP_THIS_BUILD);
  program.option("--episodes", episodes, "episodes per primitive").range(1, 10000000);
  program.flag("--paper", paper, "start from the paper-era configuration (1/240 s, paper box sizes, ...)");
  const auto time_step =
      program.option("--time-step", config.time_step, "physics time step in seconds").range(1e-4, 0.05).value_name("S");
  const auto iterations =
      program.option("--iterations", config.solver_iterations, "QuickStep iterations").range(1, 1000).value_name("K");
  const auto drag = program.option("--drag-stiffness", config.drag_stiffness,
                                   "N/m of the hook's drag spring (0: the rigid drag of before the compliant one)")
                        .range(0, 1e6)
                        .value_name("K");
  program.flag("--noisy", noisy, "the training sampler (p 0.9 heuristic + N(0, 0.05), p 0.1 uniform)");
  program.action([&] {
    SimulationConfig run = paper ? SimulationConfig::paper_era() : SimulationConfig{};
    // The given values win over the chosen preset, whatever their order on the command line.
    if (time_step.given()) run.time_step = config.time_step;
    if (iterations.given()) run.solver_iterations = config.solver_iterations;
    if (drag.given()) run.drag_stiffness = config.drag_stiffness;
    return measure(episodes, noisy, run);
  });
  return program.run(argc, argv);
}
