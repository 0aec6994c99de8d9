// Rollout throughput (Google Benchmark): twin critics + residual dynamics of the reference sizes, batch
// 10 000, a skeleton of 4 distinct skills, the plain rollout of shared/bench/torch_rollout.py (identity row
// orders, every feature predicted) and the project's own (argument orders, static features copied).
//
//   bench_rollout [--export FILE.safetensors] [benchmark flags]
//
// --export writes the weights, inputs and this build's log success in torch_rollout.py's layout, so that
//   python3 torch_rollout.py --weights FILE
// checks the agreement and times PyTorch on the same weights (launch_scripts/bench.sh rollout does both).
// Counters: sample-steps/s; GFLOP/s counts 2 FLOPs per multiply-add of the three networks, as the torch
// script does.

#include <benchmark/benchmark.h>

#include <iostream>
#include <string>
#include <vector>

#include "rollout_fixture.hpp"
#include "stap_cli/benchmark_main.hpp"
#include "stap_cli/this_build.hpp"
#include "stap_nn/safetensors.hpp"

namespace stap::nn {
namespace {

constexpr int kSteps = 4;
constexpr Eigen::Index kBatch = 10000;

struct Bench {
  Rng rng{2023};
  std::vector<std::unique_ptr<test::RandomSkill>> skills;
  RolloutProblem problem;
  std::vector<float> actions;
  Bench(bool plain) {
    for (const char* name : {"pick", "place", "pull", "push"}) skills.push_back(test::random_skill(name, 256, rng));
    problem.num_object_rows = plain ? 7 : 5;
    problem.keep_static_features = !plain;
    problem.initial_state = test::random_state(rng, problem.num_object_rows);
    for (int t = 0; t < kSteps; ++t) {
      RolloutStep step{&skills[t]->skill, {}};
      if (!plain) step.argument_rows = {1 + t, 1 + (t + 2) % 5};
      problem.steps.push_back(step);
    }
    actions = test::random_actions(rng, kSteps * kBatch);
  }
};

// args: threads, plain (1) or project rollout (0), chunk rows
void BM_Rollout(benchmark::State& state) {
  Bench b(state.range(1) != 0);
  ThreadPool pool(static_cast<int>(state.range(0)));
  BatchedRollout rollout(&pool);
  rollout.set_chunk_rows(state.range(2));
  RolloutOptions options;
  options.top_k = 10;
  RolloutResult result;
  rollout.reserve(b.problem, kBatch, options);
  rollout.run(b.problem, kBatch, b.actions.data(), options, result);
  for (auto _ : state) {
    rollout.run(b.problem, kBatch, b.actions.data(), options, result);
    benchmark::DoNotOptimize(result.log_success.data());
  }
  const double sample_steps = double(kBatch) * kSteps;
  state.counters["sample-steps/s"] = benchmark::Counter(sample_steps, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GFLOP/s"] = benchmark::Counter(
      sample_steps * BatchedRollout::flops_per_sample_step(b.skills[0]->skill) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Rollout)
    ->ArgNames({"threads", "plain", "chunk"})
    ->Args({1, 1, 256})
    ->Args({2, 1, 128})
    ->Args({2, 1, 256})
    ->Args({2, 1, 512})
    ->Args({2, 0, 256})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

void BM_PolicyRollout(benchmark::State& state) {
  Bench b(false);
  ThreadPool pool(2);
  BatchedRollout rollout(&pool);
  RolloutResult result;
  const Eigen::Index batch = state.range(0);
  rollout.run(b.problem, batch, nullptr, {}, result);
  for (auto _ : state) {
    rollout.run(b.problem, batch, nullptr, {}, result);
    benchmark::DoNotOptimize(result.log_success.data());
  }
  state.counters["sample-steps/s"] =
      benchmark::Counter(double(batch) * kSteps, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PolicyRollout)->Arg(1)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

// torch_rollout.py's layout: Linear weights [out, in], per step t and head h.
void export_check_file(const std::string& path) {
  Bench b(true);
  ThreadPool pool(2);
  BatchedRollout rollout(&pool);
  RolloutResult result;
  rollout.run(b.problem, kBatch, b.actions.data(), {}, result);
  std::vector<TensorView> tensors;
  std::vector<std::string> names;
  names.reserve(64);
  auto add_network = [&](const std::string& prefix, const MlpF& net) {
    for (int l = 0; l < net.num_layers(); ++l) {
      const MlpArchitecture& a = net.architecture();
      tensors.push_back({prefix + "." + std::to_string(l) + ".weight", DType::kF32,
                         {a.layer_outputs(l), a.layer_inputs(l)}, net.parameters().data() + a.weight_offset(l)});
      tensors.push_back({prefix + "." + std::to_string(l) + ".bias", DType::kF32, {a.layer_outputs(l)},
                         net.parameters().data() + a.bias_offset(l)});
    }
  };
  for (int t = 0; t < kSteps; ++t) {
    const RolloutSkill& skill = b.skills[t]->skill;
    for (int h = 0; h < 2; ++h) add_network("critic." + std::to_string(t) + "." + std::to_string(h), *skill.critics[h]);
    add_network("dynamics." + std::to_string(t), *skill.dynamics);
  }
  MatrixF states(kBatch, kStateDimension);
  states.rowwise() = b.problem.initial_state;
  tensors.push_back({"input.states", DType::kF32, {kBatch, kStateDimension}, states.data()});
  tensors.push_back({"input.actions", DType::kF32, {kSteps, kBatch, kActionDimension}, b.actions.data()});
  tensors.push_back({"output.logp", DType::kF32, {kBatch}, result.log_success.data()});
  write_safetensors(path, tensors, {{"description", "stap_nn bench_rollout check file"}});
  std::cout << "exported " << path << " (log success mean " << result.log_success.mean() << ", min "
            << result.log_success.minCoeff() << ", max " << result.log_success.maxCoeff() << ")\n";
}

}  // namespace
}  // namespace stap::nn

int main(int argc, char** argv) {
  stap::cli::Program program("bench_rollout", "Rollout throughput of the learned models (Google Benchmark).",
                             STAP_THIS_BUILD);
  std::string export_file;
  program.option("--export", export_file,
                 "first write the weights, inputs and log success for shared/bench/torch_rollout.py to FILE")
      .value_name("FILE");
  std::vector<std::string> benchmark_arguments;
  program.pass_through("--benchmark_", &benchmark_arguments);
  program.footer("Google Benchmark's --benchmark_* options (--benchmark_filter=REGEX, --benchmark_out=FILE, ...) pass "
                 "through.");
  program.action([&] {
    if (!export_file.empty()) stap::nn::export_check_file(export_file);
    return stap::cli::run_benchmarks(argv[0], benchmark_arguments);
  });
  return program.run(argc, argv);
}
