#include "rollout_plan.hpp"

#include <algorithm>
#include <string>

#include "gemm.hpp"
#include "stap_core/errors.hpp"

namespace stap::nn::detail {

using Eigen::Index;

namespace {

std::string where(std::size_t t, const RolloutSkill& skill) {
  return "rollout step " + std::to_string(t) + " (" + skill.name + ")";
}

// A ReLU MLP with an identity output, at least two layers, the given input and output widths.
void check_network(const MlpF* net, int in, int out, const std::string& what, const std::string& context) {
  if (net == nullptr) throw InvalidArgumentError(context + ": no " + what);
  const MlpArchitecture& a = net->architecture();
  if (a.input_size != in || (out > 0 && a.output_size != out) || (out < 0 && a.output_size < -out) ||
      a.num_layers() < 2 || a.hidden_activation != Activation::kRelu ||
      a.output_activation != Activation::kIdentity) {
    throw InvalidArgumentError(context + ": " + what + " is " + a.to_string() + ", expected " + std::to_string(in) +
                               "-…-" + std::to_string(out < 0 ? -out : out) +
                               " relu/identity with at least one hidden layer");
  }
}

FoldedLayer layer_of(const MlpF& net, int l) {
  const MlpArchitecture& a = net.architecture();
  FoldedLayer f;
  f.weight = net.parameters().data() + a.weight_offset(l);
  f.bias = net.parameters().data() + a.bias_offset(l);
  f.in = a.layer_inputs(l);
  f.out = a.layer_outputs(l);
  f.relu = l + 1 < a.num_layers();
  return f;
}

void fold_tail(const MlpF& net, Index offset, FoldedNet& out) {
  out.layers.resize(static_cast<std::size_t>(net.num_layers()));
  for (int l = 0; l < net.num_layers(); ++l) out.layers[static_cast<std::size_t>(l)] = layer_of(net, l);
  out.first_offset = offset;
}

template <std::size_t N>
void copy_order(const std::vector<int>& order, std::array<int, N>& out) {
  std::copy(order.begin(), order.end(), out.begin());
}

// Writes layer 0 of `net` (input [state in `rows` order, action]) into rows [offset, offset + out) of the
// step's fused first layer, its state columns moved to scene order.
void fold_first_layer(const MlpF& net, const std::array<int, kMaxObjects>& rows, Index offset, StepPlan& step) {
  const auto w = net.weight(0);
  const auto b = net.bias(0);
  for (Index j = 0; j < w.rows(); ++j) {
    for (int k = 0; k < kMaxObjects; ++k) {
      for (int f = 0; f < kObjectFeatures; ++f) {
        step.first_state(offset + j, rows[k] * kObjectFeatures + f) = w(j, k * kObjectFeatures + f);
      }
    }
    for (int i = 0; i < kActionDimension; ++i) step.first_action(offset + j, i) = w(j, kStateDimension + i);
    step.first_bias(offset + j) = b(j);
  }
}

}  // namespace

void check_actors(const RolloutProblem& problem) {
  for (std::size_t t = 0; t < problem.steps.size(); ++t) {
    const RolloutSkill* skill = problem.steps[t].skill;
    if (skill == nullptr) throw InvalidArgumentError("rollout step " + std::to_string(t) + ": no skill");
    check_network(skill->actor, kStateDimension, -kActionDimension, "actor", where(t, *skill) + " (policy mode)");
  }
}

void plan_rollout(const RolloutProblem& problem, bool with_actors, std::mt19937_64* shuffle,
                  std::vector<StepPlan>& steps) {
  if (problem.steps.empty()) throw InvalidArgumentError("rollout skeleton is empty");
  if (problem.num_object_rows < 0 || problem.num_object_rows >= kMaxObjects) {
    throw InvalidArgumentError("rollout: num_object_rows " + std::to_string(problem.num_object_rows) +
                               " outside [0, " + std::to_string(kMaxObjects - 1) + "]");
  }
  steps.resize(problem.steps.size());
  for (std::size_t t = 0; t < problem.steps.size(); ++t) {
    const RolloutStep& in = problem.steps[t];
    if (in.skill == nullptr) throw InvalidArgumentError("rollout step " + std::to_string(t) + ": no skill");
    const RolloutSkill& skill = *in.skill;
    const std::string context = where(t, skill);
    if (skill.critics.empty()) throw InvalidArgumentError(context + ": no critics");
    for (const MlpF* c : skill.critics) check_network(c, kStateDimension + kActionDimension, 1, "critic", context);
    check_network(skill.dynamics, kStateDimension + kActionDimension, kStateDimension, "dynamics model", context);

    StepPlan& step = steps[t];
    step.skill = &skill;
    try {
      copy_order(stap::policy_row_order(problem.num_object_rows, in.argument_rows, shuffle),
                 step.policy_rows);
      copy_order(stap::dynamics_row_order(problem.num_object_rows, in.argument_rows), step.dynamics_rows);
    } catch (const std::invalid_argument& e) {
      throw InvalidArgumentError(context + ": " + e.what());
    }

    Index width = 0;
    for (const MlpF* c : skill.critics) width += c->architecture().layer_outputs(0);
    width += skill.dynamics->architecture().layer_outputs(0);
    step.first_width = width;
    step.first_state.resize(width, kStateDimension);
    step.first_action.resize(width, kActionDimension);
    step.first_bias.resize(width);
    step.critics.resize(skill.critics.size());
    Index offset = 0;
    for (std::size_t h = 0; h < skill.critics.size(); ++h) {
      fold_first_layer(*skill.critics[h], step.policy_rows, offset, step);
      fold_tail(*skill.critics[h], offset, step.critics[h]);
      offset += skill.critics[h]->architecture().layer_outputs(0);
    }
    const MlpF& dyn = *skill.dynamics;
    fold_first_layer(dyn, step.dynamics_rows, offset, step);
    fold_tail(dyn, offset, step.dynamics);
    // The residual's rows move to scene order, so it adds straight onto the scene-ordered state.
    const int last = dyn.num_layers() - 1;
    const auto w = dyn.weight(last);
    const auto b = dyn.bias(last);
    step.dynamics_last_weight.resize(w.rows(), w.cols());
    step.dynamics_last_bias.resize(w.rows());
    for (int k = 0; k < kMaxObjects; ++k) {
      for (int f = 0; f < kObjectFeatures; ++f) {
        const Index from = k * kObjectFeatures + f, to = step.dynamics_rows[k] * kObjectFeatures + f;
        step.dynamics_last_weight.row(to) = w.row(from);
        step.dynamics_last_bias(to) = b(from);
      }
    }
    FoldedLayer& out = step.dynamics.layers.back();
    out.weight = step.dynamics_last_weight.data();
    out.bias = step.dynamics_last_bias.data();

    step.actor.layers.clear();
    if (with_actors && skill.actor != nullptr &&
        skill.actor->architecture().input_size == kStateDimension) {
      const MlpF& actor = *skill.actor;
      fold_tail(actor, 0, step.actor);
      const auto wa = actor.weight(0);
      step.actor_first_weight.resize(wa.rows(), wa.cols());
      for (int k = 0; k < kMaxObjects; ++k) {
        step.actor_first_weight.middleCols(step.policy_rows[k] * kObjectFeatures, kObjectFeatures) =
            wa.middleCols(k * kObjectFeatures, kObjectFeatures);
      }
      step.actor.layers.front().weight = step.actor_first_weight.data();
    }
  }
}

void plan_sizes(const StepPlan& step, Index rows, Index& scratch, Index& widest, Index& first_width,
                Index& actor_width) {
  auto need = [&](Index n, Index k) {
    scratch = std::max({scratch, gemm_scratch_size<float>(rows, n, k), k * (rows + n) + 64});
  };
  need(step.first_width, kStateDimension);
  need(step.first_width, kActionDimension);
  first_width = std::max(first_width, step.first_width);
  auto tail = [&](const FoldedNet& net, std::size_t from) {
    for (std::size_t l = from; l < net.layers.size(); ++l) {
      need(net.layers[l].out, net.layers[l].in);
      widest = std::max(widest, net.layers[l].out);
    }
  };
  for (const FoldedNet& c : step.critics) tail(c, 1);
  tail(step.dynamics, 1);
  if (!step.actor.layers.empty()) {
    tail(step.actor, 0);
    actor_width = std::max(actor_width, step.actor.layers.front().out);
  }
}

}  // namespace stap::nn::detail
