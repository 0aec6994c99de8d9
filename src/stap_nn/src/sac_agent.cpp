#include <cmath>
#include <limits>

#include "stap_core/errors.hpp"
#include "stap_nn/json_values.hpp"
#include "stap_nn/sac.hpp"

namespace stap::nn {

void SacConfig::validate() const {
  if (!(log_std_min < log_std_max)) {
    throw ConfigError("log_std_min", "must be below log_std_max (" + std::to_string(log_std_max) + ")");
  }
  if (num_critics < 1) throw ConfigError("num_critics", "must be at least 1");
  if (batch_size < 1) throw ConfigError("batch_size", "must be at least 1");
  if (replay_capacity < 1) throw ConfigError("replay_capacity", "must be at least 1");
  if (num_threads < 1) throw ConfigError("num_threads", "must be at least 1");
  if (!(initial_temperature > 0)) throw ConfigError("initial_temperature", "must be positive");
  for (int h : actor_hidden_sizes) {
    if (h < 1) throw ConfigError("actor_hidden_sizes", "widths must be positive");
  }
  for (int h : critic_hidden_sizes) {
    if (h < 1) throw ConfigError("critic_hidden_sizes", "widths must be positive");
  }
}

MlpArchitecture SacConfig::actor_architecture() const {
  MlpArchitecture a;
  a.input_size = kStateDimension;
  a.hidden_sizes = actor_hidden_sizes;
  a.output_size = 2 * kActionDimension;
  a.hidden_activation = Activation::kRelu;
  a.output_activation = Activation::kIdentity;
  return a;
}

MlpArchitecture SacConfig::critic_architecture() const {
  MlpArchitecture a;
  a.input_size = kStateDimension + kActionDimension;
  a.hidden_sizes = critic_hidden_sizes;
  a.output_size = 1;
  a.hidden_activation = Activation::kRelu;
  a.output_activation = Activation::kIdentity;
  return a;
}

template <typename Scalar>
SacAgentT<Scalar>::SacAgentT(const SacConfig& config, std::uint64_t init_seed)
    : config_((config.validate(), config)),
      head_(config.log_std_min, config.log_std_max),
      act_head_(config.log_std_min, config.log_std_max) {
  if (config_.num_threads > 1) pool_ = std::make_unique<ThreadPool>(config_.num_threads);
  actor_ = Mlp<Scalar>(config_.actor_architecture());
  Rng init(init_seed);
  actor_.initialize_orthogonal(init, config_.init_gain);
  for (int h = 0; h < config_.num_critics; ++h) {
    critics_.emplace_back(config_.critic_architecture());
    critics_.back().initialize_orthogonal(init, config_.init_gain);
  }
  auto adam = [&](double lr) {
    return AdamOptions{lr, config_.adam_beta1, config_.adam_beta2, config_.adam_epsilon};
  };
  actor_adam_ = Adam<Scalar>(actor_.num_parameters(), adam(config_.actor_learning_rate));
  for (const auto& c : critics_) critic_adam_.emplace_back(c.num_parameters(), adam(config_.critic_learning_rate));
  temperature_adam_ = Adam<Scalar>(1, adam(config_.temperature_learning_rate));
  log_alpha_ = ColVector<Scalar>::Constant(1, static_cast<Scalar>(std::log(config_.initial_temperature)));
  log_alpha_gradient_ = ColVector<Scalar>::Zero(1);
  critic_ws_.resize(critics_.size());
  q_ws_.resize(critics_.size());
}

template <typename Scalar>
void SacAgentT<Scalar>::build_critic_input(const ConstRowMatrixRef<Scalar>& states,
                                           const ConstRowMatrixRef<Scalar>& actions, Matrix& out) const {
  if (states.cols() != kStateDimension || actions.cols() != kActionDimension || states.rows() != actions.rows()) {
    throw InvalidArgumentError("SAC: states " + std::to_string(states.rows()) + "x" + std::to_string(states.cols()) +
                               " and actions " + std::to_string(actions.rows()) + "x" +
                               std::to_string(actions.cols()) + " (need B x 96 and B x 4)");
  }
  out.resize(states.rows(), kStateDimension + kActionDimension);
  out.leftCols(kStateDimension) = states;
  out.rightCols(kActionDimension) = actions;
}

template <typename Scalar>
Scalar SacAgentT<Scalar>::critic_loss(const ConstRowMatrixRef<Scalar>& states,
                                      const ConstRowMatrixRef<Scalar>& actions,
                                      const ConstRowMatrixRef<Scalar>& rewards, bool gradients) {
  build_critic_input(states, actions, critic_input_);
  const Eigen::Index batch = states.rows();
  if (rewards.rows() != batch || rewards.cols() != 1) throw InvalidArgumentError("SAC: rewards must be B x 1");
  Scalar loss = 0;
  output_gradient_.resize(batch, 1);
  for (std::size_t h = 0; h < critics_.size(); ++h) {
    critics_[h].forward(critic_input_, critic_ws_[h], pool_.get());
    output_gradient_ = critic_ws_[h].output() - rewards;
    loss += output_gradient_.squaredNorm() / static_cast<Scalar>(batch);
    if (gradients) {
      output_gradient_ *= Scalar(2) / static_cast<Scalar>(batch);
      critics_[h].backward(output_gradient_, critic_ws_[h], BackwardOptions{true, false}, pool_.get());
    }
  }
  return loss;
}

template <typename Scalar>
typename SacAgentT<Scalar>::ActorLoss SacAgentT<Scalar>::actor_loss(const ConstRowMatrixRef<Scalar>& states,
                                                                     const ConstRowMatrixRef<Scalar>& noise,
                                                                     bool gradients) {
  const Eigen::Index batch = states.rows();
  const Scalar inv_batch = Scalar(1) / static_cast<Scalar>(batch);
  actor_.forward(states, actor_ws_, pool_.get());
  head_.forward(actor_ws_.output(), noise);
  build_critic_input(states, head_.actions(), critic_input_);
  q_min_.resize(batch, 1);
  argmin_.resize(static_cast<std::size_t>(batch));
  for (std::size_t h = 0; h < critics_.size(); ++h) {
    critics_[h].forward(critic_input_, critic_ws_[h], pool_.get());
    const auto q = critic_ws_[h].output();
    for (Eigen::Index b = 0; b < batch; ++b) {
      if (h == 0 || q(b, 0) < q_min_(b, 0)) {
        q_min_(b, 0) = q(b, 0);
        argmin_[static_cast<std::size_t>(b)] = static_cast<int>(h);
      }
    }
  }
  const Scalar alpha = std::exp(log_alpha_[0]);
  const auto& logp = head_.log_probs();
  ActorLoss out;
  out.mean_log_prob = logp.sum() * inv_batch;
  out.mean_q = q_min_.sum() * inv_batch;
  out.loss = alpha * out.mean_log_prob - out.mean_q;
  out.log_temperature_gradient =
      alpha * (-out.mean_log_prob - static_cast<Scalar>(config_.target_entropy));
  if (!gradients) return out;

  // ∂loss/∂ã = −(1/B) ∂Q_{h*}/∂ã through the head that gave the minimum.
  action_gradient_.setZero(batch, kActionDimension);
  output_gradient_.resize(batch, 1);
  for (std::size_t h = 0; h < critics_.size(); ++h) {
    bool used = false;
    for (Eigen::Index b = 0; b < batch; ++b) {
      const bool mine = argmin_[static_cast<std::size_t>(b)] == static_cast<int>(h);
      output_gradient_(b, 0) = mine ? -inv_batch : Scalar(0);
      used = used || mine;
    }
    if (!used) continue;
    critics_[h].input_gradient(output_gradient_, critic_ws_[h], pool_.get());
    action_gradient_ += critic_ws_[h].input_gradient().rightCols(kActionDimension);
  }
  log_prob_gradient_.setConstant(batch, 1, alpha * inv_batch);
  head_.backward(action_gradient_, log_prob_gradient_);
  actor_.backward(head_.raw_gradient(), actor_ws_, BackwardOptions{true, false}, pool_.get());
  return out;
}

template <typename Scalar>
SacUpdateMetrics SacAgentT<Scalar>::update(const ConstRowMatrixRef<Scalar>& states,
                                           const ConstRowMatrixRef<Scalar>& actions,
                                           const ConstRowMatrixRef<Scalar>& rewards, Rng& rng) {
  SacUpdateMetrics m;
  // Critics.
  m.critic_loss = static_cast<double>(critic_loss(states, actions, rewards, true));
  {
    std::vector<ColVector<Scalar>*> grads;
    grads.reserve(critics_.size());
    for (auto& c : critics_) grads.push_back(&c.gradients());
    m.critic_grad_norm = clip_by_global_norm<Scalar>(grads, config_.max_grad_norm);
  }
  for (std::size_t h = 0; h < critics_.size(); ++h) critic_adam_[h].step(critics_[h].parameters(), critics_[h].gradients());

  // Actor, against the updated critics.
  const Eigen::Index batch = states.rows();
  noise_.resize(batch, kActionDimension);
  for (Eigen::Index i = 0; i < noise_.size(); ++i) noise_.data()[i] = static_cast<Scalar>(standard_normal(rng));
  m.temperature = static_cast<double>(temperature());
  const ActorLoss a = actor_loss(states, noise_, true);
  m.actor_grad_norm = clip_by_global_norm<Scalar>({&actor_.gradients()}, config_.max_grad_norm);
  actor_adam_.step(actor_.parameters(), actor_.gradients());

  // Temperature.
  log_alpha_gradient_[0] = a.log_temperature_gradient;
  temperature_adam_.step(log_alpha_, log_alpha_gradient_);

  m.actor_loss = static_cast<double>(a.loss);
  m.entropy = -static_cast<double>(a.mean_log_prob);
  m.q_mean = static_cast<double>(a.mean_q);
  return m;
}

template <typename Scalar>
void SacAgentT<Scalar>::act(const ConstRowMatrixRef<Scalar>& states, bool deterministic, Rng* rng, Matrix& actions) {
  if (states.cols() != kStateDimension) {
    throw InvalidArgumentError("SAC: states have " + std::to_string(states.cols()) + " columns, expected 96");
  }
  actor_.forward(states, act_ws_, pool_.get());
  if (deterministic) {
    SquashedGaussian<Scalar>::deterministic_actions(act_ws_.output(), actions);
    return;
  }
  if (!rng) throw InvalidArgumentError("SAC: sampling actions needs a random generator");
  act_noise_.resize(states.rows(), kActionDimension);
  for (Eigen::Index i = 0; i < act_noise_.size(); ++i) act_noise_.data()[i] = static_cast<Scalar>(standard_normal(*rng));
  act_head_.forward(act_ws_.output(), act_noise_);
  actions = act_head_.actions();
}

template <typename Scalar>
ActionVector SacAgentT<Scalar>::act(const StateVector& state, bool deterministic, Rng* rng) {
  const Matrix s = state.template cast<Scalar>();
  Matrix a;
  act(s, deterministic, rng, a);
  return a.row(0).template cast<float>();
}

template <typename Scalar>
void SacAgentT<Scalar>::q_values(const ConstRowMatrixRef<Scalar>& states, const ConstRowMatrixRef<Scalar>& actions,
                                 Matrix& q) {
  build_critic_input(states, actions, q_input_);
  for (std::size_t h = 0; h < critics_.size(); ++h) {
    critics_[h].forward(q_input_, q_ws_[h], pool_.get());
    if (h == 0) {
      q = q_ws_[h].output();
    } else {
      q = q.cwiseMin(q_ws_[h].output());
    }
  }
  q = q.cwiseMax(Scalar(0)).cwiseMin(Scalar(1));
}

template <typename Scalar>
std::vector<std::pair<std::string, const Mlp<Scalar>*>> SacAgentT<Scalar>::named_networks() const {
  std::vector<std::pair<std::string, const Mlp<Scalar>*>> out;
  out.emplace_back("actor", &actor_);
  for (std::size_t h = 0; h < critics_.size(); ++h) out.emplace_back("critic." + std::to_string(h), &critics_[h]);
  return out;
}

template class SacAgentT<float>;
template class SacAgentT<double>;

// ---- model files -----------------------------------------------------------------------------------------------

namespace {
constexpr const char* kSacKind = "sac_skill";
}

ModelExpectations sac_model_expectations(const SacConfig& config, const SkillEnvironmentInfo& environment) {
  ModelExpectations e;
  e.kind = kSacKind;
  e.skill = environment.skill;
  e.state_layout = environment.state_layout;
  e.normalization = environment.normalization;
  e.simulator_preset = environment.simulator_preset;
  e.networks.push_back({"actor", config.actor_architecture()});
  for (int h = 0; h < config.num_critics; ++h) e.networks.push_back({"critic." + std::to_string(h), config.critic_architecture()});
  return e;
}

void save_sac_model(const std::string& stem, const SacAgent& agent, const SkillEnvironmentInfo& environment,
                    const Json& training, const Json& metrics) {
  ModelManifest m;
  m.kind = kSacKind;
  m.skill = environment.skill;
  m.state_layout = environment.state_layout;
  m.normalization = environment.normalization;
  m.simulator_preset = environment.simulator_preset;
  Json s = Json::object();
  s["state_dimension"] = kStateDimension;
  s["action_dimension"] = kActionDimension;
  s["actor_head"] = "tanh_gaussian";
  s["log_std_min"] = agent.config().log_std_min;
  s["log_std_max"] = agent.config().log_std_max;
  s["deterministic_action"] = "tanh(mu)";
  s["critic_aggregation"] = "min";
  s["critic_clip"] = std::vector<double>{0.0, 1.0};
  s["temperature"] = static_cast<double>(agent.temperature());
  m.settings = s;
  m.training = training;
  m.metrics = metrics;
  save_model(stem, m, agent.named_networks());
}

ModelManifest load_sac_model(const std::string& stem, const SkillEnvironmentInfo& environment, SacAgent& agent) {
  const LoadedModel model = load_model(stem, sac_model_expectations(agent.config(), environment));
  const Json& s = model.manifest.settings;
  try {
    const double lo = json_double(s.at("log_std_min")), hi = json_double(s.at("log_std_max"));
    if (lo != agent.config().log_std_min || hi != agent.config().log_std_max) {
      throw ModelMismatchError("model " + stem + " does not match this build: actor log sigma range: the file has [" +
                               std::to_string(lo) + ", " + std::to_string(hi) + "], this build expects [" +
                               std::to_string(agent.config().log_std_min) + ", " +
                               std::to_string(agent.config().log_std_max) + "]");
    }
    if (s.contains("temperature")) {
      agent.set_log_temperature(std::log(static_cast<float>(json_double(s.at("temperature")))));
    }
  } catch (const Json::exception& e) {
    throw FileFormatError(model_paths(stem).manifest + ": settings: " + e.what());
  }
  agent.actor().parameters() = model.network("actor").parameters();
  for (int h = 0; h < agent.num_critics(); ++h) {
    agent.critic(h).parameters() = model.network("critic." + std::to_string(h)).parameters();
  }
  return model.manifest;
}

}  // namespace stap::nn
