#pragma once

// Random skills of the reference sizes for the rollout tests: orthogonally initialised networks whose
// critics' output layers are scaled and shifted so that Q lands mostly inside (0, 1), and whose dynamics
// make small residual steps (so neither clamp hides a wrong computation).

#include <memory>
#include <vector>

#include "stap_nn/random.hpp"
#include "stap_nn/rollout.hpp"

namespace stap::nn::test {

struct RandomSkill {
  std::vector<std::unique_ptr<MlpF>> networks;  // critics…, dynamics, actor
  RolloutSkill skill;
};

inline MlpArchitecture mlp_architecture(int in, int hidden, int out) {
  MlpArchitecture a;
  a.input_size = in;
  a.hidden_sizes = {hidden, hidden};
  a.output_size = out;
  return a;
}

inline std::unique_ptr<RandomSkill> random_skill(const char* name, int hidden, Rng& rng, int heads = 2) {
  auto r = std::make_unique<RandomSkill>();
  r->skill.name = name;
  auto make = [&](int in, int out, float scale, float shift) {
    auto net = std::make_unique<MlpF>(mlp_architecture(in, hidden, out));
    net->initialize_orthogonal(rng);
    net->weight(2) *= scale;
    net->bias(2).setConstant(shift);
    r->networks.push_back(std::move(net));
    return r->networks.back().get();
  };
  for (int h = 0; h < heads; ++h) r->skill.critics.push_back(make(100, 1, 0.3f, 0.5f));
  r->skill.dynamics = make(100, 96, 0.05f, 0.0f);
  r->skill.actor = make(96, 8, 1.0f, 0.0f);
  return r;
}

inline StateVector random_state(Rng& rng, int num_object_rows) {
  StateVector s = StateVector::Zero();
  for (int i = 0; i < (num_object_rows + 1) * kObjectFeatures; ++i) s(i) = float(uniform(rng, -0.45, 0.45));
  return s;
}

inline std::vector<float> random_actions(Rng& rng, Eigen::Index count) {
  std::vector<float> a(static_cast<std::size_t>(count) * kActionDimension);
  for (float& x : a) x = float(uniform(rng, -1, 1));
  return a;
}

}  // namespace stap::nn::test
