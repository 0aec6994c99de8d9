// SCOD on a 1-D toy: a network fitted on x ∈ [−1, 1] is more uncertain far from the data (x = ±4) than
// inside it; the factors are deterministic and survive a save/load round trip; the Jacobian the sketch
// uses matches finite differences.

#include <gtest/gtest.h>

#include <cmath>

#include "jacobian.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/regression_trainer.hpp"
#include "stap_nn/scod.hpp"

namespace stap::nn {
namespace {

MlpArchitecture toy_architecture() {
  MlpArchitecture a;
  a.input_size = 1;
  a.hidden_sizes = {32, 32};
  a.output_size = 1;
  return a;
}

// sin(3x) on 400 points of [−1, 1], fitted for 3000 steps.
struct Toy {
  MatrixF x, y;
  std::vector<MlpF> heads;
  Toy(int num_heads) {
    Rng rng(5);
    x.resize(400, 1);
    y.resize(400, 1);
    for (int i = 0; i < 400; ++i) {
      x(i, 0) = float(uniform(rng, -1, 1));
      y(i, 0) = std::sin(3 * x(i, 0)) * 0.4f + 0.5f;
    }
    for (int h = 0; h < num_heads; ++h) {
      heads.emplace_back(toy_architecture());
      Rng init(100 + h);
      heads.back().initialize_orthogonal(init);
      RegressionConfig c;
      c.learning_rate = 3e-3;
      c.batch_size = 64;
      c.train_steps = 3000;
      c.seed = h;
      c.checkpoint_every = 0;
      RegressionTrainerOptions o;
      o.output_directory = testing::TempDir();
      o.name = "scod_toy_" + std::to_string(h);
      std::remove((o.output_directory + "/" + o.name + ".checkpoint.safetensors").c_str());
      RegressionTrainer(c, heads.back(), x, y, o).train();
    }
  }
};

ScodConfig toy_config() {
  ScodConfig c;
  c.num_eigs = 10;
  c.sketch_size = 64;
  c.num_samples = 400;
  return c;
}

TEST(Scod, JacobianMatchesFiniteDifferences) {
  Rng rng(1);
  MlpArchitecture a = toy_architecture();
  a.input_size = 3;
  MlpF net(a);
  net.initialize_orthogonal(rng);
  for (Eigen::Index i = 0; i < net.num_parameters(); ++i) net.parameters()(i) += float(uniform(rng, -0.1, 0.1));
  MlpF::Matrix x(2, 3);
  x << 0.3f, -0.2f, 0.5f, -0.4f, 0.1f, 0.2f;
  detail::JacobianWorkspace ws;
  ws.reserve(a, 2);
  MatrixF J(2, net.num_parameters());
  detail::jacobian_rows(net, x, 0, ws, J.data(), J.cols());
  Mlp<double> d = net.cast<double>();
  const Eigen::MatrixXd xd = x.cast<double>();
  for (Eigen::Index p = 0; p < net.num_parameters(); p += 37) {
    const double h = 1e-6, keep = d.parameters()(p);
    d.parameters()(p) = keep + h;
    const auto up = d.predict(xd);
    d.parameters()(p) = keep - h;
    const auto down = d.predict(xd);
    d.parameters()(p) = keep;
    for (int r = 0; r < 2; ++r) EXPECT_NEAR(J(r, p), (up(r, 0) - down(r, 0)) / (2 * h), 1e-4) << "parameter " << p;
  }
}

TEST(Scod, LargerStdFarFromTheData) {
  Toy toy(2);
  ThreadPool pool(2);
  std::vector<ScodFactors> factors;
  for (const MlpF& h : toy.heads) factors.push_back(fit_scod(h, toy.x, toy_config(), &pool));
  EXPECT_GE(factors[0].eigenvalues(0), factors[0].eigenvalues(9));
  ScodCritic scod({&toy.heads[0], &toy.heads[1]}, factors, 1.0);
  scod.reserve(64, 1);
  MatrixF probe(7, 1);
  probe << -4, -0.8f, -0.3f, 0, 0.4f, 0.9f, 4;
  float mean[7], std[7];
  scod.evaluate(probe, mean, std, 0);
  const float inside = std::max({std[1], std[2], std[3], std[4], std[5]});
  EXPECT_GT(std[0], 3 * inside);
  EXPECT_GT(std[6], 3 * inside);
  EXPECT_NEAR(mean[3], 0.5f, 0.1f);

  // Deterministic, and the cache round-trips.
  const ScodFactors again = fit_scod(toy.heads[0], toy.x, toy_config(), nullptr);
  EXPECT_EQ(again.basis, factors[0].basis);
  const std::string path = testing::TempDir() + "/scod_factors.safetensors";
  save_scod_factors(path, "key-1", factors);
  std::vector<ScodFactors> loaded;
  EXPECT_FALSE(load_scod_factors(path, "key-2", loaded));
  ASSERT_TRUE(load_scod_factors(path, "key-1", loaded));
  EXPECT_EQ(loaded[1].basis, factors[1].basis);
  EXPECT_EQ(loaded[1].eigenvalues, factors[1].eigenvalues);
}

}  // namespace
}  // namespace stap::nn
