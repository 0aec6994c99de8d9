#include <gtest/gtest.h>

#include <cmath>

#include "stap_nn/json_config.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/sac.hpp"
#include "stap_nn/squashed_gaussian.hpp"

namespace stap::nn {
namespace {

using MatrixD = RowMatrix<double>;

MatrixD normal_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale = 1.0) {
  MatrixD m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * standard_normal(rng);
  return m;
}

// Relative error, with absolute error for gradients below 1e-4 (where central differences lose digits).
double relative_error(double a, double b) { return std::fabs(a - b) / std::max({1e-4, std::fabs(a), std::fabs(b)}); }

SacConfig tiny_config() {
  SacConfig c;
  c.actor_hidden_sizes = {8, 8};
  c.critic_hidden_sizes = {8, 8};
  c.num_threads = 1;
  return c;
}

TEST(SquashedGaussian, LogProbIsTheDensityOfTheSquashedAction) {
  Rng rng(1);
  const MatrixD raw = normal_matrix(6, 8, rng);
  const MatrixD noise = normal_matrix(6, 4, rng);
  SquashedGaussian<double> head(-5, 2);
  head.forward(raw, noise);
  for (int b = 0; b < 6; ++b) {
    double expected = 0;
    for (int i = 0; i < 4; ++i) {
      const double ls = -5 + 3.5 * (std::tanh(raw(b, 4 + i)) + 1);
      const double sd = std::exp(ls);
      const double a = head.actions()(b, i);
      const double u = std::atanh(a);
      // N(u; μ, σ) / |da/du|
      expected += -0.5 * std::pow((u - raw(b, i)) / sd, 2) - std::log(sd) - 0.5 * std::log(2 * M_PI) -
                  std::log(1 - a * a);
      EXPECT_GE(ls, -5.0);
      EXPECT_LE(ls, 2.0);
    }
    EXPECT_NEAR(head.log_probs()(b, 0), expected, 1e-6);
  }
  MatrixD det;
  SquashedGaussian<double>::deterministic_actions(raw, det);
  EXPECT_TRUE(det.isApprox(raw.leftCols(4).array().tanh().matrix()));
}

TEST(SquashedGaussian, GradientMatchesFiniteDifferences) {
  Rng rng(2);
  MatrixD raw = normal_matrix(5, 8, rng);
  const MatrixD noise = normal_matrix(5, 4, rng);
  const MatrixD wa = normal_matrix(5, 4, rng);
  const MatrixD wl = normal_matrix(5, 1, rng);
  SquashedGaussian<double> head(-5, 2);
  auto loss = [&](const MatrixD& r) {
    SquashedGaussian<double> h(-5, 2);
    h.forward(r, noise);
    return (h.actions().array() * wa.array()).sum() + (h.log_probs().array() * wl.array()).sum();
  };
  head.forward(raw, noise);
  head.backward(wa, wl);
  const double h = 1e-6;
  double worst = 0;
  for (Eigen::Index i = 0; i < raw.size(); ++i) {
    MatrixD up = raw, down = raw;
    up.data()[i] += h;
    down.data()[i] -= h;
    worst = std::max(worst, relative_error((loss(up) - loss(down)) / (2 * h), head.raw_gradient().data()[i]));
  }
  EXPECT_LT(worst, 1e-6);
}

struct LossInputs {
  MatrixD states, actions, rewards, noise;
};

LossInputs random_inputs(Rng& rng, int batch) {
  LossInputs in;
  in.states = normal_matrix(batch, kStateDimension, rng, 0.3);
  in.actions = normal_matrix(batch, kActionDimension, rng, 0.5).array().tanh().matrix();
  in.rewards = MatrixD(batch, 1);
  for (int b = 0; b < batch; ++b) in.rewards(b, 0) = uniform01(rng) < 0.5 ? 1.0 : 0.0;
  in.noise = normal_matrix(batch, kActionDimension, rng);
  return in;
}

// The critic loss's parameter gradients (every critic, every parameter) against central differences.
TEST(SacLosses, CriticGradientMatchesFiniteDifferences) {
  Rng rng(3);
  SacAgentT<double> agent(tiny_config(), 11);
  const LossInputs in = random_inputs(rng, 12);
  agent.critic_loss(in.states, in.actions, in.rewards, true);
  const double h = 1e-6;
  for (int c = 0; c < agent.num_critics(); ++c) {
    const Eigen::VectorXd analytic = agent.critic(c).gradients();
    double worst = 0;
    for (Eigen::Index i = 0; i < agent.critic(c).num_parameters(); ++i) {
      double& p = agent.critic(c).parameters()[i];
      const double saved = p;
      p = saved + h;
      const double up = agent.critic_loss(in.states, in.actions, in.rewards, false);
      p = saved - h;
      const double down = agent.critic_loss(in.states, in.actions, in.rewards, false);
      p = saved;
      const double numeric = (up - down) / (2 * h);
      if (std::fabs(numeric) + std::fabs(analytic[i]) > 1e-9) worst = std::max(worst, relative_error(numeric, analytic[i]));
    }
    EXPECT_LT(worst, 1e-5) << "critic " << c;
  }
}

// The actor loss's gradient through the critics' input gradient, the min over heads and the squashed
// Gaussian, against central differences; and the temperature gradient.
TEST(SacLosses, ActorGradientMatchesFiniteDifferences) {
  Rng rng(4);
  SacConfig config = tiny_config();
  config.initial_temperature = 0.3;
  SacAgentT<double> agent(config, 12);
  const LossInputs in = random_inputs(rng, 10);
  const auto result = agent.actor_loss(in.states, in.noise, true);
  const Eigen::VectorXd analytic = agent.actor().gradients();
  const double h = 1e-6;
  double worst = 0;
  for (Eigen::Index i = 0; i < agent.actor().num_parameters(); ++i) {
    double& p = agent.actor().parameters()[i];
    const double saved = p;
    p = saved + h;
    const double up = agent.actor_loss(in.states, in.noise, false).loss;
    p = saved - h;
    const double down = agent.actor_loss(in.states, in.noise, false).loss;
    p = saved;
    const double numeric = (up - down) / (2 * h);
    if (std::fabs(numeric) + std::fabs(analytic[i]) > 1e-9) worst = std::max(worst, relative_error(numeric, analytic[i]));
  }
  EXPECT_LT(worst, 1e-5);
  // Critic parameter gradients were not touched by the actor loss.
  EXPECT_TRUE(agent.critic(0).gradients().isZero());

  // Temperature loss mean(α(−log π − H̄)) differentiated with respect to log α.
  auto temperature_loss = [&](double log_alpha) {
    return std::exp(log_alpha) * (-result.mean_log_prob - config.target_entropy);
  };
  const double la = agent.log_temperature();
  EXPECT_NEAR(result.log_temperature_gradient, (temperature_loss(la + h) - temperature_loss(la - h)) / (2 * h), 1e-7);
}

TEST(SacAgent, UpdatesDoNotDependOnTheThreadCount) {
  SacConfig config;
  config.actor_hidden_sizes = {64, 64};
  config.critic_hidden_sizes = {64, 64};
  config.batch_size = 300;  // three chunks
  SacConfig two = config;
  two.num_threads = 2;
  SacAgent a(config, 5), b(two, 5);
  Rng data(6), ra(7), rb(7);
  for (int step = 0; step < 3; ++step) {
    SacBatch batch;
    batch.states = normal_matrix(300, kStateDimension, data, 0.3).cast<float>();
    batch.actions = normal_matrix(300, kActionDimension, data, 0.5).array().tanh().matrix().cast<float>();
    batch.rewards = (normal_matrix(300, 1, data).array() > 0).cast<float>().matrix();
    const SacUpdateMetrics ma = a.update(batch, ra), mb = b.update(batch, rb);
    EXPECT_EQ(ma.critic_loss, mb.critic_loss);
    EXPECT_EQ(ma.actor_loss, mb.actor_loss);
  }
  EXPECT_TRUE(a.actor().parameters() == b.actor().parameters());
  EXPECT_TRUE(a.critic(1).parameters() == b.critic(1).parameters());
  EXPECT_EQ(a.log_temperature(), b.log_temperature());
}

TEST(SacAgent, ActingAndQValues) {
  SacAgent agent(tiny_config(), 1);
  Rng rng(2);
  StateVector s = StateVector::Random() * 0.3f;
  const ActionVector det = agent.act(s, true, nullptr);
  EXPECT_EQ(agent.act(s, true, nullptr), det);  // deterministic
  const ActionVector sample = agent.act(s, false, &rng);
  EXPECT_TRUE((sample.array().abs() <= 1.0f).all());
  EXPECT_THROW(agent.act(s, false, nullptr), InvalidArgumentError);
  MatrixF states = MatrixF::Random(7, kStateDimension), actions = MatrixF::Random(7, kActionDimension), q;
  agent.q_values(states, actions, q);
  ASSERT_EQ(q.rows(), 7);
  EXPECT_TRUE((q.array() >= 0).all() && (q.array() <= 1).all());
  EXPECT_FLOAT_EQ(agent.temperature(), 0.1f);
  EXPECT_THROW(agent.q_values(MatrixF::Zero(2, 95), MatrixF::Zero(2, 4), q), InvalidArgumentError);
  SacConfig bad = tiny_config();
  bad.log_std_min = 3;
  EXPECT_THROW(SacAgent(bad, 0), ConfigError);
}

TEST(SacConfig, LoadsFromYamlAndValidates) {
  SacConfig c;
  config::load_config(YAML::Load("batch_size: 64\nactor_hidden_sizes: [32, 32]\nseed: 9"), c);
  EXPECT_EQ(c.batch_size, 64);
  EXPECT_EQ(c.actor_hidden_sizes, (std::vector<int>{32, 32}));
  EXPECT_EQ(c.seed, 9);
  EXPECT_EQ(c.critic_learning_rate, 1e-4);  // defaults are the reference's
  EXPECT_EQ(c.initial_temperature, 0.1);
  EXPECT_EQ(c.target_entropy, -4.0);
  try {
    config::load_config(YAML::Load("batch_size: 0"), c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "batch_size");
  }
  EXPECT_THROW(config::load_config(YAML::Load("learning_rate: 0.1"), c), ConfigError);
  EXPECT_EQ(config_to_json(c).at("batch_size").get<std::int64_t>(), 64);
}

}  // namespace
}  // namespace stap::nn
