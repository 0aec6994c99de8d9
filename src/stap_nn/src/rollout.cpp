#include "stap_nn/rollout.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "gemm.hpp"
#include "rollout_plan.hpp"
#include "stap_core/errors.hpp"

namespace stap::nn {

using Eigen::Index;
using detail::FoldedLayer;
using detail::FoldedNet;
using detail::StepPlan;

QUncertainty::~QUncertainty() = default;

namespace {

constexpr float kLogFloor = 1e-6f;

// Per-worker activations and GEMM packing buffers of one chunk.
struct Worker {
  MatrixF first;        // chunk × (sum of first-layer widths of the step's networks)
  MatrixF ping, pong;   // chunk × widest hidden layer
  MatrixF head;         // chunk × 96: a network's output (Q-head, dynamics residual, actor μ/log σ)
  MatrixF actor_first;  // chunk × actor's first-layer width
  MatrixF policy_input; // chunk × 100, only for the uncertainty models
  VectorF q_min;
  VectorF scratch;
};

// out[rows × layer.out] = act(in · Wᵀ + b): the bias is the GEMM's initial C.
void run_layer(const FoldedLayer& layer, Index rows, const float* in, Index ld_in, float* out, Index ld_out,
               float* scratch, Index scratch_size) {
  for (Index r = 0; r < rows; ++r) std::copy_n(layer.bias, layer.out, out + r * ld_out);
  detail::gemm_add<false, true>(rows, layer.out, layer.in, in, ld_in, layer.weight, layer.in, out, ld_out, scratch,
                                scratch_size);
  if (layer.relu) {
    for (Index r = 0; r < rows; ++r) {
      float* y = out + r * ld_out;
      for (Index j = 0; j < layer.out; ++j) y[j] = std::max(y[j], 0.0f);
    }
  }
}

// Layers 1.. of `net` on its slice of the first layer's output; returns where the last output lies (Worker::head).
void run_tail(const FoldedNet& net, Index rows, const float* first, Index ld_first, Worker& w) {
  const float* in = first + net.first_offset;
  Index ld_in = ld_first;
  const Index last = static_cast<Index>(net.layers.size()) - 1;
  for (Index l = 1; l <= last; ++l) {
    MatrixF& target = l == last ? w.head : (l % 2 ? w.ping : w.pong);
    run_layer(net.layers[static_cast<std::size_t>(l)], rows, in, ld_in, target.data(), target.cols(), w.scratch.data(),
              w.scratch.size());
    in = target.data();
    ld_in = target.cols();
  }
}

}  // namespace

struct BatchedRollout::Impl {
  ThreadPool* pool = nullptr;
  Index chunk_rows = 256;
  std::vector<StepPlan> steps;
  std::vector<Worker> workers;
  Index capacity = 0;   // batch the state buffer holds
  MatrixF states;       // (T + 1)·capacity × 96: ŝ_t of sample b at row t·capacity + b
  std::vector<int> order;

  int num_workers() const { return pool ? pool->size() : 1; }
  void reserve_workers(Index scratch_needed, Index widest, Index first_width, Index actor_width);
  void ensure_capacity(const RolloutProblem& problem, Index batch, const RolloutOptions& options);
  void run_chunk(const RolloutProblem& problem, Index batch, Index r0, Index rows, const float* actions,
                 bool uncertainty, RolloutResult& result, Worker& w);
};

void BatchedRollout::Impl::reserve_workers(Index scratch_needed, Index widest, Index first_width,
                                           Index actor_width) {
  workers.resize(static_cast<std::size_t>(num_workers()));
  for (Worker& w : workers) {
    auto grow = [&](MatrixF& m, Index cols) {
      if (m.rows() < chunk_rows || m.cols() < cols) m.resize(chunk_rows, cols);  // wider is fine: ld = cols()
    };
    grow(w.first, first_width);
    grow(w.ping, widest);
    grow(w.pong, widest);
    grow(w.head, std::max<Index>(widest, kStateDimension));
    grow(w.actor_first, std::max<Index>(actor_width, 1));
    grow(w.policy_input, kStateDimension + kActionDimension);
    if (w.q_min.size() < chunk_rows) w.q_min.resize(chunk_rows);
    if (w.scratch.size() < scratch_needed) w.scratch.resize(scratch_needed);
  }
}

BatchedRollout::BatchedRollout(ThreadPool* pool) : impl_(std::make_unique<Impl>()) { impl_->pool = pool; }
BatchedRollout::~BatchedRollout() = default;

void BatchedRollout::set_chunk_rows(Index rows) {
  if (rows < 1) throw InvalidArgumentError("rollout chunk rows must be ≥ 1");
  impl_->chunk_rows = rows;
  impl_->workers.clear();
}

void BatchedRollout::reserve(const RolloutProblem& problem, Index max_batch, const RolloutOptions& options) {
  detail::plan_rollout(problem, /*with_actors=*/true, nullptr, impl_->steps);  // both modes: the actor is small
  impl_->ensure_capacity(problem, max_batch, options);
}

void BatchedRollout::Impl::ensure_capacity(const RolloutProblem& problem, Index batch, const RolloutOptions& options) {
  Index scratch = 0, widest = 1, first_width = 1, actor_width = 1;
  for (const StepPlan& step : steps) {
    detail::plan_sizes(step, chunk_rows, scratch, widest, first_width, actor_width);
    if (options.compute_uncertainty && step.skill->uncertainty) {
      step.skill->uncertainty->reserve(chunk_rows, num_workers());
    }
  }
  reserve_workers(scratch, widest, first_width, actor_width);
  const Index T = static_cast<Index>(problem.steps.size());
  if (batch > capacity || states.rows() < (T + 1) * capacity) {
    capacity = std::max(capacity, batch);
    states.resize((T + 1) * capacity, kStateDimension);
  }
  if (Index(order.capacity()) < batch) order.reserve(static_cast<std::size_t>(batch));
}

void BatchedRollout::run(const RolloutProblem& problem, Index batch, const float* actions,
                         const RolloutOptions& options, RolloutResult& result) {
  Impl& m = *impl_;
  if (batch < 1) throw InvalidArgumentError("rollout batch must be ≥ 1, got " + std::to_string(batch));
  if (options.top_k < 0 || options.top_k > batch) {
    throw InvalidArgumentError("rollout top_k " + std::to_string(options.top_k) + " outside [0, " +
                               std::to_string(batch) + "]");
  }
  const bool policy_mode = actions == nullptr;
  if (policy_mode) detail::check_actors(problem);
  const Index T = static_cast<Index>(problem.steps.size());
  if (T == 0) throw InvalidArgumentError("rollout skeleton is empty");
  // Folds this call's orderings, then grows the buffers if this problem needs more (neither allocates once
  // the plans and buffers have their sizes).
  detail::plan_rollout(problem, policy_mode, problem.shuffle_rng, m.steps);
  m.ensure_capacity(problem, batch, options);
  const Index capacity = m.capacity;
  m.states.row(0) = problem.initial_state;
  for (Index b = 1; b < batch; ++b) m.states.row(b) = problem.initial_state;

  result.log_success.resize(batch);
  result.q_mean.resize(T, batch);
  result.q_std.resize(T, batch);
  if (policy_mode) result.actions.resize(T * batch, kActionDimension);

  const Index chunk = m.chunk_rows;
  const int chunks = static_cast<int>((batch + chunk - 1) / chunk);
  auto task = [&](int c, int worker) {
    const Index r0 = c * chunk;
    m.run_chunk(problem, batch, r0, std::min(chunk, batch - r0), actions, options.compute_uncertainty, result,
                m.workers[static_cast<std::size_t>(worker)]);
  };
  if (m.pool) {
    m.pool->run(chunks, task);
  } else {
    for (int c = 0; c < chunks; ++c) task(c, 0);
  }

  // Top k: highest log success first, ties by the lower index.
  m.order.resize(static_cast<std::size_t>(batch));
  std::iota(m.order.begin(), m.order.end(), 0);
  const float* logp = result.log_success.data();
  std::partial_sort(m.order.begin(), m.order.begin() + options.top_k, m.order.end(),
                    [logp](int a, int b) { return logp[a] > logp[b] || (logp[a] == logp[b] && a < b); });
  result.best.assign(m.order.begin(), m.order.begin() + options.top_k);
  result.best_states.resize(options.top_k * (T + 1), kStateDimension);
  for (int i = 0; i < options.top_k; ++i) {
    for (Index t = 0; t <= T; ++t) {
      result.best_states.row(i * (T + 1) + t) = m.states.row(t * capacity + result.best[static_cast<std::size_t>(i)]);
    }
  }
}

void BatchedRollout::Impl::run_chunk(const RolloutProblem& problem, Index batch, Index r0, Index rows,
                                     const float* actions, bool uncertainty, RolloutResult& result, Worker& w) {
  const Index T = static_cast<Index>(steps.size());
  const int real_rows = problem.num_object_rows + 1;
  float* logp = result.log_success.data() + r0;
  std::fill_n(logp, rows, 0.0f);
  for (Index t = 0; t < T; ++t) {
    const StepPlan& step = steps[static_cast<std::size_t>(t)];
    const float* s = states.data() + (t * capacity + r0) * kStateDimension;
    float* next = states.data() + ((t + 1) * capacity + r0) * kStateDimension;

    // The actions of this step: given, or the deterministic policy's.
    const float* a = nullptr;
    if (actions) {
      a = actions + (t * batch + r0) * kActionDimension;
    } else {
      const FoldedNet& actor = step.actor;
      run_layer(actor.layers[0], rows, s, kStateDimension, w.actor_first.data(), w.actor_first.cols(),
                w.scratch.data(), w.scratch.size());
      run_tail(actor, rows, w.actor_first.data(), w.actor_first.cols(), w);
      float* out = result.actions.data() + (t * batch + r0) * kActionDimension;
      for (Index r = 0; r < rows; ++r) {
        for (int i = 0; i < kActionDimension; ++i) {
          out[r * kActionDimension + i] = std::clamp(std::tanh(w.head(r, i)), -1.0f, 1.0f);
        }
      }
      a = out;
    }

    // First layers of every network at once: C = b + a·W_aᵀ, then += ŝ·W_sᵀ, then ReLU.
    const Index width = step.first_width;
    float* first = w.first.data();
    const Index ld = w.first.cols();
    for (Index r = 0; r < rows; ++r) std::copy_n(step.first_bias.data(), width, first + r * ld);
    detail::gemm_add<false, true>(rows, width, kActionDimension, a, kActionDimension, step.first_action.data(),
                                  kActionDimension, first, ld, w.scratch.data(), w.scratch.size());
    detail::gemm_add<false, true>(rows, width, kStateDimension, s, kStateDimension, step.first_state.data(),
                                  kStateDimension, first, ld, w.scratch.data(), w.scratch.size());
    for (Index r = 0; r < rows; ++r) {
      float* y = first + r * ld;
      for (Index j = 0; j < width; ++j) y[j] = std::max(y[j], 0.0f);
    }

    // Critics: min over the heads.
    float* q = w.q_min.data();
    for (std::size_t h = 0; h < step.critics.size(); ++h) {
      run_tail(step.critics[h], rows, first, ld, w);
      for (Index r = 0; r < rows; ++r) q[r] = h == 0 ? w.head(r, 0) : std::min(q[r], w.head(r, 0));
    }
    float* mean = result.q_mean.data() + t * batch + r0;
    float* std = result.q_std.data() + t * batch + r0;
    for (Index r = 0; r < rows; ++r) {
      logp[r] += std::log(std::clamp(q[r], kLogFloor, 1.0f));
      mean[r] = std::clamp(q[r], 0.0f, 1.0f);
      std[r] = 0.0f;
    }
    if (uncertainty && step.skill->uncertainty) {
      // The uncertainty models see the critic input itself: policy order + action.
      for (Index r = 0; r < rows; ++r) {
        float* x = w.policy_input.data() + r * w.policy_input.cols();
        for (int k = 0; k < kMaxObjects; ++k) {
          std::copy_n(s + r * kStateDimension + step.policy_rows[k] * kObjectFeatures, kObjectFeatures,
                      x + k * kObjectFeatures);
        }
        std::copy_n(a + r * kActionDimension, kActionDimension, x + kStateDimension);
      }
      step.skill->uncertainty->evaluate(w.policy_input.topRows(rows), mean, std,
                                        static_cast<int>(&w - workers.data()));
    }

    // Dynamics: residual in scene order (folded), clamped; static features and empty rows copied.
    run_tail(step.dynamics, rows, first, ld, w);
    for (Index r = 0; r < rows; ++r) {
      const float* x = s + r * kStateDimension;
      const float* f = w.head.data() + r * w.head.cols();
      float* y = next + r * kStateDimension;
      std::copy_n(x, kStateDimension, y);
      for (int row = 0; row < real_rows; ++row) {
        const int end = problem.keep_static_features ? feature::kFirstStatic : kObjectFeatures;
        for (int i = row * kObjectFeatures, e = i + end; i < e; ++i) y[i] = std::clamp(x[i] + f[i], -0.5f, 0.5f);
      }
    }
  }
}

double BatchedRollout::flops_per_sample_step(const RolloutSkill& skill) {
  double macs = skill.dynamics ? skill.dynamics->architecture().macs_per_sample() : 0.0;
  for (const MlpF* c : skill.critics) macs += c->architecture().macs_per_sample();
  return 2.0 * macs;
}

}  // namespace stap::nn
