#pragma once

// A skill library of random networks of the reference sizes, written to a directory as the trainers write
// the real one (sac.* and dynamics.* per skill), and a scene to run it on.

#include <filesystem>
#include <string>

#include "stap_interfaces/msg/Skills.h"
#include "stap_nn/dynamics_model.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_nn/random.hpp"

namespace skill_server::test {

inline stap::nn::MlpF random_mlp(int in, int out, float scale, float shift, stap::nn::Rng& rng) {
  stap::nn::MlpArchitecture a;
  a.input_size = in;
  a.hidden_sizes = {256, 256};
  a.output_size = out;
  stap::nn::MlpF net(a);
  net.initialize_orthogonal(rng);
  net.weight(2) *= scale;
  net.bias(2).setConstant(shift);
  return net;
}

/// Writes pick/place/pull/push under `dir`; `dynamics_table` lets a test plant a mismatched manifest.
inline void write_library(const std::string& dir,
                          const stap::NormalizationTable& dynamics_table = stap::NormalizationTable::head()) {
  stap::nn::Rng rng(11);
  for (const char* skill : {"pick", "place", "pull", "push"}) {
    const std::string base = dir + "/" + skill;
    std::filesystem::create_directories(base);
    const auto actor = random_mlp(96, 8, 1.0f, 0.0f, rng);
    const auto c0 = random_mlp(100, 1, 0.3f, 0.5f, rng), c1 = random_mlp(100, 1, 0.3f, 0.5f, rng);
    const auto dyn = random_mlp(100, 96, 0.05f, 0.0f, rng);
    stap::nn::ModelManifest m;
    m.kind = "sac_skill";
    m.skill = skill;
    m.state_layout = stap::kStateLayoutId;
    stap::nn::save_model(base + "/sac", m, {{"actor", &actor}, {"critic.0", &c0}, {"critic.1", &c1}});
    m.kind = stap::nn::kDynamicsKind;
    m.normalization = dynamics_table;
    stap::nn::save_model(base + "/dynamics", m, {{stap::nn::kDynamicsNetwork, &dyn}});
  }
}

inline stap::msg::ObjectState object(const std::string& name, const std::string& kind, double x, double y, double z,
                                     double sx, double sy, double sz) {
  stap::msg::ObjectState o;
  o.name(name);
  o.kind(kind);
  o.position().x(x);
  o.position().y(y);
  o.position().z(z);
  o.box_size().x(sx);
  o.box_size().y(sy);
  o.box_size().z(sz);
  return o;
}

/// End effector above the table; table, a red box, a hook.
inline stap::msg::WorldState scene() {
  stap::msg::WorldState s;
  s.end_effector().position().x(0.4);
  s.end_effector().position().z(0.4);
  s.objects().push_back(object("table", "table", 0.3, 0, -0.005, 0, 0, 0));
  s.objects().push_back(object("red_box", "box", 0.5, 0.1, 0.03, 0.05, 0.05, 0.06));
  auto hook = object("hook", "hook", 0.4, -0.2, 0.01, 0, 0, 0);
  hook.head_length(0.15);
  hook.handle_length(0.3);
  hook.handle_y(-1);
  s.objects().push_back(hook);
  return s;
}

inline stap::msg::SkillCall call(const std::string& skill, std::vector<std::string> args) {
  stap::msg::SkillCall c;
  c.skill(skill);
  c.arguments(std::move(args));
  return c;
}

/// pick(hook, table), pull(red_box, hook) with `batch` uniform plans.
inline stap::msg::RolloutRequest rollout_request(uint32_t batch, uint32_t top_k = 2) {
  stap::msg::RolloutRequest r;
  r.initial_state(scene());
  r.skeleton({call("pick", {"hook", "table"}), call("pull", {"red_box", "hook"})});
  r.action_source(stap::msg::ROLLOUT_ACTIONS_GIVEN);
  r.batch(batch);
  r.top_k(top_k);
  stap::nn::Rng rng(5);
  for (uint32_t i = 0; i < 2 * batch * 4; ++i) r.actions().push_back(float(stap::nn::uniform(rng, -1, 1)));
  return r;
}

}  // namespace skill_server::test
