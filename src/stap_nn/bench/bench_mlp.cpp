// MLP and SAC throughput (Google Benchmark). Run:
//   install/stap_nn/lib/stap_nn/bench_mlp                     (everything)
//   install/stap_nn/lib/stap_nn/bench_mlp --benchmark_filter=Forward
// Counters: GFLOP/s counts the multiply-adds of the matrix products as 2 FLOPs each (forward: 2·B·Σ in·out;
// backward: the weight gradient 2·B·Σ in·out plus the hidden layers' input gradients); real time, since the
// pool's threads do part of the work.

#include <benchmark/benchmark.h>

#include <memory>

#include "stap_nn/mlp.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/replay_buffer.hpp"
#include "stap_nn/sac.hpp"

namespace stap::nn {
namespace {

MlpArchitecture architecture(int which) {
  MlpArchitecture a;
  a.hidden_sizes = {256, 256};
  switch (which) {
    case 0: a.input_size = 100; a.output_size = 1; break;   // critic (96 + 4) → 1
    case 1: a.input_size = 96; a.output_size = 8; break;    // actor 96 → (μ, log σ)
    default: a.input_size = 100; a.output_size = 96; break;  // dynamics (96 + 4) → 96
  }
  return a;
}

const char* architecture_name(int which) {
  return which == 0 ? "critic" : which == 1 ? "actor" : "dynamics";
}

MatrixF random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  MatrixF m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(uniform(rng, -0.5, 0.5));
  return m;
}

// args: architecture, batch, threads
void BM_Forward(benchmark::State& state) {
  const MlpArchitecture a = architecture(static_cast<int>(state.range(0)));
  const Eigen::Index batch = state.range(1);
  const int threads = static_cast<int>(state.range(2));
  Rng rng(0);
  MlpF net(a);
  net.initialize_orthogonal(rng);
  const MatrixF x = random_matrix(batch, a.input_size, rng);
  auto pool = std::make_unique<ThreadPool>(threads);
  MlpWorkspaceF ws;
  ws.reserve(a, batch, threads);
  for (auto _ : state) {
    net.forward(x, ws, pool.get());
    benchmark::DoNotOptimize(ws.output().data());
    benchmark::ClobberMemory();
  }
  const double flops = 2.0 * batch * a.macs_per_sample();
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["samples/s"] = benchmark::Counter(double(batch), benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(std::string(architecture_name(static_cast<int>(state.range(0)))));
}

void BM_ForwardBackward(benchmark::State& state) {
  const MlpArchitecture a = architecture(static_cast<int>(state.range(0)));
  const Eigen::Index batch = state.range(1);
  const int threads = static_cast<int>(state.range(2));
  Rng rng(0);
  MlpF net(a);
  net.initialize_orthogonal(rng);
  const MatrixF x = random_matrix(batch, a.input_size, rng);
  const MatrixF g = random_matrix(batch, a.output_size, rng);
  auto pool = std::make_unique<ThreadPool>(threads);
  MlpWorkspaceF ws;
  ws.reserve(a, batch, threads);
  for (auto _ : state) {
    net.forward(x, ws, pool.get());
    net.backward(g, ws, BackwardOptions{true, false}, pool.get());
    benchmark::DoNotOptimize(net.gradients().data());
    benchmark::ClobberMemory();
  }
  double hidden_input_macs = 0;
  for (int l = 1; l < a.num_layers(); ++l) hidden_input_macs += double(a.layer_inputs(l)) * a.layer_outputs(l);
  const double flops = 2.0 * batch * (2 * a.macs_per_sample() + hidden_input_macs);
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["samples/s"] = benchmark::Counter(double(batch), benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(std::string(architecture_name(static_cast<int>(state.range(0)))));
}

void mlp_args(benchmark::internal::Benchmark* b) {
  for (int which : {0, 1, 2}) {
    for (int batch : {1, 64, 1024, 10000}) {
      for (int threads : {1, 2}) b->Args({which, batch, threads});
    }
  }
  b->ArgNames({"net", "batch", "threads"});
}

BENCHMARK(BM_Forward)->Apply(mlp_args)->UseRealTime()->MinTime(0.2);
BENCHMARK(BM_ForwardBackward)->Apply(mlp_args)->UseRealTime()->MinTime(0.2);

// One SAC gradient update (critics, actor, temperature) on a replay buffer of random transitions.
// args: batch, threads
void BM_SacUpdate(benchmark::State& state) {
  SacConfig config;
  config.batch_size = static_cast<int>(state.range(0));
  config.num_threads = static_cast<int>(state.range(1));
  SacAgent agent(config, 0);
  ReplayBuffer buffer(4096);
  Rng rng(1);
  for (int i = 0; i < 4096; ++i) {
    Transition t;
    for (int k = 0; k < kStateDimension; ++k) {
      t.state[k] = static_cast<float>(uniform(rng, -0.5, 0.5));
      t.next_state[k] = t.state[k];
    }
    for (int k = 0; k < kActionDimension; ++k) t.action[k] = static_cast<float>(uniform(rng, -1, 1));
    t.reward = uniform01(rng) < 0.3 ? 1.0f : 0.0f;
    t.num_object_rows = 4;
    t.num_argument_rows = 1;
    buffer.add(t);
  }
  SacBatch batch;
  for (auto _ : state) {
    buffer.sample(config.batch_size, rng, config.shuffle_other_objects, batch);
    benchmark::DoNotOptimize(agent.update(batch, rng));
  }
  state.counters["updates/s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SacUpdate)->ArgsProduct({{256, 1024}, {1, 2}})->ArgNames({"batch", "threads"})->UseRealTime()->MinTime(1.0);

}  // namespace
}  // namespace stap::nn

BENCHMARK_MAIN();
