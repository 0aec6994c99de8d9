#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stap_core/errors.hpp"
#include "stap_nn/adam.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/random.hpp"

namespace stap::nn {
namespace {

template <typename S>
RowMatrix<S> random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale = 1.0) {
  RowMatrix<S> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<S>(scale * standard_normal(rng));
  return m;
}

MlpArchitecture small_arch(Activation hidden, Activation output) {
  MlpArchitecture a;
  a.input_size = 5;
  a.hidden_sizes = {7, 6};
  a.output_size = 3;
  a.hidden_activation = hidden;
  a.output_activation = output;
  return a;
}

// Loss L = Σ w ⊙ net(x): dL/dy = w.
double weighted_output(const Mlp<double>& net, const RowMatrix<double>& x, const RowMatrix<double>& w) {
  return (net.predict(x).array() * w.array()).sum();
}

double relative_error(double a, double b) { return std::fabs(a - b) / std::max({1e-8, std::fabs(a), std::fabs(b)}); }

TEST(MlpArchitecture, CountsOffsetsAndText) {
  const MlpArchitecture a = small_arch(Activation::kRelu, Activation::kIdentity);
  EXPECT_EQ(a.num_layers(), 3);
  EXPECT_EQ(a.num_parameters(), 7 * 6 + 6 * 8 + 3 * 7);
  EXPECT_EQ(a.weight_offset(0), 0);
  EXPECT_EQ(a.bias_offset(0), 35);
  EXPECT_EQ(a.weight_offset(1), 42);
  EXPECT_EQ(a.bias_offset(2), 42 + 48 + 18);
  EXPECT_EQ(a.to_string(), "5-7-6-3 relu/identity");
  EXPECT_DOUBLE_EQ(a.macs_per_sample(), 35 + 42 + 18);
  MlpArchitecture bad = a;
  bad.hidden_sizes = {0};
  EXPECT_THROW(bad.validate(), InvalidArgumentError);
  EXPECT_EQ(parse_activation("tanh"), Activation::kTanh);
  EXPECT_THROW(parse_activation("gelu"), InvalidArgumentError);
}

TEST(BatchChunks, PartitionDependsOnBatchOnlyAndNeverShrinks) {
  int previous = 0;
  for (Eigen::Index b = 1; b <= 20000; ++b) {
    const BatchChunks c = plan_batch_chunks(b);
    ASSERT_GE(c.count, previous) << b;
    ASSERT_LE(c.count, BatchChunks::kMaxChunks);
    ASSERT_EQ(c.begin(c.count - 1) + c.rows(c.count - 1), b);
    ASSERT_GT(c.rows(c.count - 1), 0);
    if (b >= BatchChunks::kMinChunkRows) {
      ASSERT_GE(c.rows(0), BatchChunks::kMinChunkRows / 2);
    }
    previous = c.count;
  }
  EXPECT_EQ(plan_batch_chunks(64).count, 1);
  EXPECT_EQ(plan_batch_chunks(256).count, 2);
  EXPECT_EQ(plan_batch_chunks(1024).count, 8);
  EXPECT_EQ(plan_batch_chunks(10000).count, 16);
}

class MlpGradientCheck : public ::testing::TestWithParam<std::pair<Activation, Activation>> {};

// Every layer type: parameter and input gradients against central differences, in double precision.
TEST_P(MlpGradientCheck, MatchesFiniteDifferences) {
  const auto [hidden, output] = GetParam();
  Rng rng(7);
  Mlp<double> net(small_arch(hidden, output));
  net.initialize_orthogonal(rng, 1.0);
  // Non-zero biases so that every bias gradient is exercised away from symmetric points.
  for (int l = 0; l < net.num_layers(); ++l) net.bias(l) = random_matrix<double>(1, net.bias(l).size(), rng, 0.3);
  const auto x = random_matrix<double>(9, 5, rng);
  const auto w = random_matrix<double>(9, 3, rng);

  MlpWorkspace<double> ws;
  net.forward(x, ws);
  net.backward(w, ws, BackwardOptions{true, true});
  const Eigen::VectorXd analytic = net.gradients();
  const RowMatrix<double> analytic_input = ws.input_gradient();

  const double h = 1e-6;
  double worst = 0;
  for (Eigen::Index i = 0; i < net.num_parameters(); ++i) {
    const double saved = net.parameters()[i];
    net.parameters()[i] = saved + h;
    const double up = weighted_output(net, x, w);
    net.parameters()[i] = saved - h;
    const double down = weighted_output(net, x, w);
    net.parameters()[i] = saved;
    const double numeric = (up - down) / (2 * h);
    if (std::fabs(numeric) + std::fabs(analytic[i]) > 1e-7) worst = std::max(worst, relative_error(numeric, analytic[i]));
  }
  EXPECT_LT(worst, 1e-5) << "parameter gradients, " << to_string(hidden) << "/" << to_string(output);

  worst = 0;
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      RowMatrix<double> xp = x, xm = x;
      xp(r, c) += h;
      xm(r, c) -= h;
      const double numeric = (weighted_output(net, xp, w) - weighted_output(net, xm, w)) / (2 * h);
      worst = std::max(worst, relative_error(numeric, analytic_input(r, c)));
    }
  }
  EXPECT_LT(worst, 1e-5) << "input gradients";

  // input_gradient() on a const network gives the same input gradient and leaves the parameter gradients.
  const Eigen::VectorXd before = net.gradients();
  static_cast<const Mlp<double>&>(net).input_gradient(w, ws);
  EXPECT_TRUE(ws.input_gradient().isApprox(analytic_input, 1e-14));
  EXPECT_EQ(net.gradients(), before);
}

INSTANTIATE_TEST_SUITE_P(AllActivations, MlpGradientCheck,
                         ::testing::Values(std::make_pair(Activation::kRelu, Activation::kIdentity),
                                           std::make_pair(Activation::kTanh, Activation::kIdentity),
                                           std::make_pair(Activation::kIdentity, Activation::kTanh),
                                           std::make_pair(Activation::kRelu, Activation::kRelu)));

// A multi-chunk batch (per-chunk gradients summed) equals the sum of the gradients of its pieces.
TEST(Mlp, ChunkedBatchGradientIsTheSumOverSamples) {
  Rng rng(3);
  MlpArchitecture a = small_arch(Activation::kTanh, Activation::kIdentity);
  Mlp<double> net(a);
  net.initialize_orthogonal(rng);
  const auto x = random_matrix<double>(300, 5, rng);  // three chunks of 100
  const auto w = random_matrix<double>(300, 3, rng);
  ASSERT_EQ(plan_batch_chunks(300).count, 3);
  MlpWorkspace<double> ws;
  net.forward(x, ws);
  net.backward(w, ws);
  const Eigen::VectorXd whole = net.gradients();
  Eigen::VectorXd summed = Eigen::VectorXd::Zero(net.num_parameters());
  for (int part = 0; part < 3; ++part) {
    MlpWorkspace<double> small;
    net.forward(x.middleRows(part * 100, 100), small);
    net.backward(w.middleRows(part * 100, 100), small);
    summed += net.gradients();
  }
  EXPECT_TRUE(whole.isApprox(summed, 1e-12));
}

// The float network agrees with its double twin.
TEST(Mlp, FloatMatchesDouble) {
  Rng rng(11);
  MlpArchitecture a;
  a.input_size = 100;
  a.hidden_sizes = {256, 256};
  a.output_size = 8;
  MlpF net(a);
  net.initialize_orthogonal(rng);
  const Mlp<double> twin = net.cast<double>();
  const MatrixF x = random_matrix<float>(200, 100, rng, 0.3);
  const MatrixF w = random_matrix<float>(200, 8, rng);
  MlpWorkspaceF ws;
  net.forward(x, ws);
  net.backward(w, ws);
  Mlp<double> twin_mut = twin;
  MlpWorkspace<double> wsd;
  twin_mut.forward(x.cast<double>(), wsd);
  twin_mut.backward(w.cast<double>(), wsd);
  EXPECT_LT((ws.output().cast<double>() - wsd.output()).norm() / wsd.output().norm(), 1e-5);
  EXPECT_LT((net.gradients().cast<double>() - twin_mut.gradients()).norm() / twin_mut.gradients().norm(), 1e-4);
}

// Two threads compute exactly the bits that one does (forward, parameter and input gradients).
TEST(Mlp, ResultsDoNotDependOnTheThreadCount) {
  Rng rng(5);
  MlpArchitecture a;
  a.input_size = 100;
  a.hidden_sizes = {256, 256};
  a.output_size = 1;
  MlpF one(a);
  one.initialize_orthogonal(rng);
  MlpF two = one;
  ThreadPool pool(2);
  for (Eigen::Index batch : {1, 77, 256, 1000}) {
    const MatrixF x = random_matrix<float>(batch, 100, rng, 0.3);
    const MatrixF w = random_matrix<float>(batch, 1, rng);
    MlpWorkspaceF ws1, ws2;
    one.forward(x, ws1);
    one.backward(w, ws1, BackwardOptions{true, true});
    two.forward(x, ws2, &pool);
    two.backward(w, ws2, BackwardOptions{true, true}, &pool);
    EXPECT_TRUE(MatrixF(ws1.output()) == MatrixF(ws2.output())) << batch;
    EXPECT_TRUE(one.gradients() == two.gradients()) << batch;
    EXPECT_TRUE(MatrixF(ws1.input_gradient()) == MatrixF(ws2.input_gradient())) << batch;
  }
}

TEST(Mlp, OrthogonalInitialisation) {
  Rng rng(1);
  MlpArchitecture a;
  a.input_size = 10;
  a.hidden_sizes = {32};
  a.output_size = 4;
  Mlp<double> net(a);
  net.initialize_orthogonal(rng, 1.0);
  // Tall W (32×10): orthonormal columns; wide W (4×32): orthonormal rows; zero biases.
  EXPECT_TRUE((net.weight(0).transpose() * net.weight(0)).isIdentity(1e-12));
  EXPECT_TRUE((net.weight(1) * net.weight(1).transpose()).isIdentity(1e-12));
  EXPECT_TRUE(net.bias(0).isZero());
  EXPECT_TRUE(net.bias(1).isZero());
  Rng again(1);
  Mlp<double> same(a);
  same.initialize_orthogonal(again, 1.0);
  EXPECT_EQ(net.parameters(), same.parameters());
  Mlp<double> scaled(a);
  Rng third(1);
  scaled.initialize_orthogonal(third, 2.0);
  EXPECT_TRUE(scaled.parameters().isApprox(2.0 * net.parameters()));
}

TEST(Mlp, RejectsBadShapes) {
  MlpF net(small_arch(Activation::kRelu, Activation::kIdentity));
  MlpWorkspaceF ws;
  EXPECT_THROW(net.forward(MatrixF::Zero(3, 4), ws), InvalidArgumentError);
  EXPECT_THROW(net.forward(MatrixF::Zero(0, 5), ws), InvalidArgumentError);
  EXPECT_THROW(net.backward(MatrixF::Zero(3, 3), ws), FailedPreconditionError);
  net.forward(MatrixF::Zero(3, 5), ws);
  EXPECT_THROW(net.backward(MatrixF::Zero(2, 3), ws), InvalidArgumentError);
}

// A small regression learned to a tolerance: y = sin(2 x0) + x1² − 0.5 x2 on [−1, 1]³.
TEST(Mlp, LearnsASmallRegression) {
  Rng rng(2024);
  MlpArchitecture a;
  a.input_size = 3;
  a.hidden_sizes = {64, 64};
  a.output_size = 1;
  MlpF net(a);
  net.initialize_orthogonal(rng);
  Adam<float> adam(net.num_parameters(), AdamOptions{3e-3});
  auto target = [](const MatrixF& x) {
    MatrixF y(x.rows(), 1);
    for (Eigen::Index i = 0; i < x.rows(); ++i) y(i, 0) = std::sin(2 * x(i, 0)) + x(i, 1) * x(i, 1) - 0.5f * x(i, 2);
    return y;
  };
  auto sample = [&](Eigen::Index n) {
    MatrixF x(n, 3);
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(uniform(rng, -1, 1));
    return x;
  };
  MlpWorkspaceF ws;
  MatrixF grad(128, 1);
  for (int step = 0; step < 1500; ++step) {
    const MatrixF x = sample(128);
    const MatrixF y = target(x);
    net.forward(x, ws);
    grad = (ws.output() - y) * (2.0f / 128);
    net.backward(grad, ws);
    adam.step(net.parameters(), net.gradients());
  }
  const MatrixF x = sample(2000);
  const double mse = (net.predict(x) - target(x)).squaredNorm() / 2000;
  EXPECT_LT(mse, 2e-3);  // the target's variance is ≈ 0.6
}

TEST(Adam, MatchesTheFormulaAndMinimises) {
  Adam<double> adam(2, AdamOptions{0.1, 0.9, 0.999, 1e-8});
  Eigen::VectorXd p(2), g(2);
  p << 1.0, -2.0;
  g << 0.5, -4.0;
  adam.step(p, g);
  // First step: m̂ = g, v̂ = g², so each parameter moves by lr·sign(g) (up to ε).
  EXPECT_NEAR(p[0], 0.9, 1e-7);
  EXPECT_NEAR(p[1], -1.9, 1e-7);
  const double p1 = p[0];
  // Second step by hand.
  Eigen::VectorXd g2(2);
  g2 << 1.0, 1.0;
  const double m0 = 0.9 * 0.05 + 0.1 * 1.0, v0 = 0.999 * 0.001 * 0.25 + 0.001 * 1.0;
  const double expected = p1 - 0.1 / (1 - 0.81) * m0 / (std::sqrt(v0) / std::sqrt(1 - 0.999 * 0.999) + 1e-8);
  adam.step(p, g2);
  EXPECT_NEAR(p[0], expected, 1e-12);
  EXPECT_EQ(adam.steps(), 2);

  Adam<float> opt(3, AdamOptions{0.05});
  Eigen::VectorXf x = Eigen::VectorXf::Constant(3, 3.0f);
  for (int i = 0; i < 500; ++i) {
    Eigen::VectorXf grad = 2 * (x - Eigen::Vector3f(1, -1, 0.5f));
    opt.step(x, grad);
  }
  EXPECT_LT((x - Eigen::Vector3f(1, -1, 0.5f)).norm(), 1e-2);
  EXPECT_THROW(opt.step(x, Eigen::VectorXf::Zero(2)), InvalidArgumentError);
}

TEST(ClipByGlobalNorm, ScalesAllGradientsTogether) {
  Eigen::VectorXf a(2), b(1);
  a << 3, 0;
  b << 4;
  EXPECT_NEAR(clip_by_global_norm<float>({&a, &b}, 0.0), 5.0, 1e-6);  // measure only
  EXPECT_FLOAT_EQ(a[0], 3);
  EXPECT_NEAR(clip_by_global_norm<float>({&a, &b}, 1.0), 5.0, 1e-6);
  EXPECT_NEAR(std::sqrt(a.squaredNorm() + b.squaredNorm()), 1.0, 1e-5);
  EXPECT_NEAR(a[0] / b[0], 0.75, 1e-6);
  EXPECT_NEAR(clip_by_global_norm<float>({&a, &b}, 10.0), 1.0, 1e-5);  // below the limit: unchanged
  EXPECT_NEAR(std::sqrt(a.squaredNorm() + b.squaredNorm()), 1.0, 1e-5);
}

}  // namespace
}  // namespace stap::nn
