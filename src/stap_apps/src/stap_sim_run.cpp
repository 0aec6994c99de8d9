// `stap_sim run`: generates a task's scene for a seed, executes its skeleton in the simulator with heuristic,
// noisy or given actions, prints each step's outcome and, with --render, writes one PNG per step (the failure
// reason written on the frame) and an overview sheet. Stops at the first failed step, as closed-loop execution
// does. Exit status 0 when the run completed (whether or not the task succeeded), 1 for errors, 2 for bad usage.

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "stap_cli/cli.hpp"
#include "stap_render/sequence.hpp"
#include "stap_sim/heuristics.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/simulator.hpp"
#include "stap_sim/task_spec.hpp"
#include "stap_sim_commands.hpp"

namespace stap::apps {
namespace {

struct Options {
  std::string task;
  std::uint64_t seed = 0;
  std::string actions = "heuristic";
  std::string render_dir;
  std::string tasks_dir;
};

// Actions given in a file: one 4-vector per skeleton step.
std::vector<sim::Action> read_actions(const std::string& file, std::size_t steps) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw cli::UsageError("--actions: cannot read '" + file + "': " + e.what());
  }
  if (!root.IsSequence() || root.size() != steps) {
    throw cli::UsageError("--actions " + file + ": expected a list of " + std::to_string(steps) + " actions");
  }
  std::vector<sim::Action> actions;
  for (std::size_t i = 0; i < steps; ++i) {
    if (!root[i].IsSequence() || root[i].size() != 4) {
      throw cli::UsageError("--actions " + file + ": step " + std::to_string(i + 1) + " is not a list of 4 numbers");
    }
    sim::Action action{};
    for (int j = 0; j < 4; ++j) action[j] = root[i][j].as<double>();
    actions.push_back(action);
  }
  return actions;
}

std::string action_text(const sim::Action& a) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "[%.2f, %.2f, %.2f, %.2f]", a[0], a[1], a[2], a[3]);
  return buffer;
}

int run(const Options& o) {
  const sim::TaskSpec task = sim::load_task(o.task, o.tasks_dir);
  sim::SceneGenerator generator(task);
  const sim::GeneratedScene scene = generator.generate(o.seed);
  const std::size_t steps = scene.skeleton.size();
  std::vector<sim::Action> given;
  if (o.actions != "heuristic" && o.actions != "noisy") given = read_actions(o.actions, steps);

  sim::Simulator simulator;
  simulator.restore(scene.snapshot);
  simulator.set_seed(o.seed);
  std::mt19937_64 rng(o.seed);
  std::printf("task %s, seed %llu: %zu objects, %zu steps (scene in %d attempt%s)\n", task.name.c_str(),
              static_cast<unsigned long long>(o.seed), scene.objects.size(), steps, scene.attempts,
              scene.attempts == 1 ? "" : "s");

  std::vector<render::SequenceFrame> frames;
  frames.push_back({scene.snapshot, task.name + " seed " + std::to_string(o.seed) + ": initial scene", true, "", {}, {}});
  int succeeded = 0;
  for (std::size_t t = 0; t < steps; ++t) {
    const sim::SkeletonAction& step = scene.skeleton[t];
    const WorldSnapshot before = simulator.snapshot();
    sim::Action action{};
    if (!given.empty()) action = given[t];
    else if (o.actions == "noisy") action = sim::sample_action(step.skill, before, step.args, rng);
    else action = sim::heuristic_action(step.skill, before, step.args, rng);
    const sim::PrimitiveResult result = simulator.execute(step.call(action));
    const std::string caption = std::to_string(t + 1) + "/" + std::to_string(steps) + " " + step.to_string() +
                                " a=" + action_text(action);
    std::printf("  %s -> %s (simulated %.2f s, wall %.1f ms)\n", caption.c_str(),
                result.success() ? "success" : (std::string("FAILED: ") + sim::to_string(result.failure) + ": " +
                                                result.message).c_str(),
                result.simulated_time, result.wall_time * 1e3);
    frames.push_back({result.state, caption, result.success(),
                      result.success() ? "" : std::string(sim::to_string(result.failure)) + ": " + result.message,
                      {}, {}});
    if (!result.success()) break;
    ++succeeded;
  }
  std::printf("task success: %s, sub-goals completed: %d/%zu\n", succeeded == static_cast<int>(steps) ? "yes" : "no",
              succeeded, steps);
  if (!o.render_dir.empty()) {
    const std::string prefix = task.name + "_seed" + std::to_string(o.seed);
    const auto paths = render::write_sequence_pngs(frames, o.render_dir, prefix);
    std::printf("wrote %zu pictures: %s ... %s\n", paths.size(), paths.front().c_str(), paths.back().c_str());
  }
  return 0;
}

}  // namespace

void add_run_command(cli::Command& program) {
  auto o = std::make_shared<Options>();
  cli::Command& c = program.subcommand("run", "execute a task's skeleton in the simulator, print each step and render it");
  c.option("--task", o->task, "a task (or a path to a task .yaml file)").required().value_name("NAME");
  c.seed(o->seed, "scene seed; also seeds the simulator and the noisy actions");
  c.option("--actions", o->actions,
           "heuristic: the reference heuristics; noisy: the training sampler (heuristic + N(0, 0.05) with p 0.9, "
           "uniform with p 0.1); or a YAML file with one list of 4 normalised numbers per step, e.g. "
           "[[0, 0, 0, 0], [0.1, -0.5, 0, 0.3]]")
      .value_name("KIND|FILE");
  c.option("--render", o->render_dir,
           "write DIR/<task>_seed<N>_00.png (the initial scene), one PNG per executed step and "
           "DIR/<task>_seed<N>_overview.png (empty: no pictures)")
      .value_name("DIR");
  c.option("--tasks-dir", o->tasks_dir, "where the task files are (empty: $STAP_TASKS_DIR, then the installed tasks)")
      .value_name("DIR");
  c.footer("Generates the task's scene for the seed, executes its plan skeleton step by step and prints each "
           "outcome;\nstops at the first failed step. Exit status 0 when the run completed (whether or not the "
           "task succeeded),\n1 for errors, 2 for bad usage.");
  c.action([o] { return run(*o); });
}

}  // namespace stap::apps
