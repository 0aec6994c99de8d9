// The dynamics trainer learns a toy linear system (s' = s + A·[s, a] on a few features), resumes a killed
// run to the same parameters, and the model file records the held-out metrics.

#include <gtest/gtest.h>

#include <filesystem>

#include "stap_nn/dynamics_trainer.hpp"

namespace stap::nn {
namespace {

// Two real rows (end effector + one object): x, y of the object move linearly with the action and its own
// position; everything else stays.
ReplayBuffer toy_buffer(int n, Rng& rng) {
  ReplayBuffer b(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Transition t;
    t.num_object_rows = 1;
    t.num_argument_rows = 1;
    for (int j = 0; j < 2 * kObjectFeatures; ++j) t.state(j) = float(uniform(rng, -0.3, 0.3));
    for (int j = 0; j < kActionDimension; ++j) t.action(j) = float(uniform(rng, -1, 1));
    t.next_state = t.state;
    t.next_state(12) += 0.1f * t.action(0) - 0.2f * t.state(12);
    t.next_state(13) += 0.05f * t.action(1) + 0.1f * t.state(0);
    t.reward = i % 5 == 0 ? 0.0f : 1.0f;  // failures are skipped
    if (t.reward == 0.0f) t.next_state(12) = 0.4f;
    b.add(t);
  }
  return b;
}

SkillEnvironmentInfo toy_info() {
  SkillEnvironmentInfo info;
  info.skill = "toy";
  return info;
}

DynamicsConfig toy_config() {
  DynamicsConfig c;
  c.hidden_sizes = {32, 32};
  c.training.learning_rate = 2e-3;
  c.training.batch_size = 64;
  c.training.train_steps = 3000;
  c.training.log_every = 500;
  c.training.eval_every = 1000;
  c.training.checkpoint_every = 1000;
  return c;
}

TEST(Dynamics, LearnsToyLinearSystem) {
  Rng rng(1);
  const ReplayBuffer buffer = toy_buffer(2000, rng);
  const std::string dir = testing::TempDir() + "/dynamics_toy";
  std::filesystem::remove_all(dir);
  int reports = 0;
  DynamicsTrainingOptions options{dir, [&](const RegressionProgress& p) { reports += p.step > 0; }};
  const DynamicsMetrics m = train_dynamics(toy_config(), buffer, toy_info(), options);
  EXPECT_EQ(m.transitions, 160);  // 10 % of the 1600 successes
  EXPECT_LT(m.mse, 2e-5);
  EXPECT_LT(m.position_error_median_m, 0.003);
  EXPECT_EQ(reports, 6);
  const LoadedModel model = load_model(dir + "/dynamics", dynamics_model_expectations(toy_info(), {32, 32}));
  EXPECT_NEAR(model.manifest.metrics.at("holdout").at("position_error_median_m").get<double>(),
              m.position_error_median_m, 1e-9);
  EXPECT_TRUE(std::filesystem::exists(dir + "/dynamics.train.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/dynamics.eval.csv"));
  EXPECT_THROW(load_model(dir + "/dynamics", dynamics_model_expectations(toy_info(), {64, 64})), ModelMismatchError);
}

TEST(Dynamics, ResumedRunEqualsUninterruptedRun) {
  Rng rng(2);
  const ReplayBuffer buffer = toy_buffer(500, rng);
  DynamicsConfig c = toy_config();
  c.training.train_steps = 400;
  c.training.checkpoint_every = 100;
  const DynamicsDataset data = successful_transitions(buffer);
  const MatrixF residuals = data.targets - data.inputs.leftCols(kStateDimension);
  auto run = [&](const std::string& dir, bool interrupt) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    MlpF net(dynamics_architecture(c.hidden_sizes));
    Rng init(0);
    net.initialize_orthogonal(init);
    RegressionTrainerOptions o;
    o.output_directory = dir;
    if (interrupt) {
      RegressionTrainer first(c.training, net, data.inputs, residuals, o);
      first.train(250);  // "killed" after 250 steps: the last checkpoint is at 200
    }
    MlpF fresh(dynamics_architecture(c.hidden_sizes));
    fresh.parameters() = net.parameters();
    RegressionTrainer second(c.training, fresh, data.inputs, residuals, o);
    EXPECT_EQ(second.resume(), interrupt);
    if (!interrupt) {
      Rng again(0);
      fresh.initialize_orthogonal(again);
    }
    second.train();
    return fresh.parameters();
  };
  const VectorF a = run(testing::TempDir() + "/dyn_a", false);
  const VectorF b = run(testing::TempDir() + "/dyn_b", true);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace stap::nn
