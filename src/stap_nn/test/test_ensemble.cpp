// The critic ensemble on a 1-D toy: members fitted on x ∈ [−1, 1] disagree more far from the data.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "stap_nn/ensemble.hpp"
#include "stap_nn/random.hpp"

namespace stap::nn {
namespace {

TEST(Ensemble, LargerStdFarFromTheData) {
  Rng rng(3);
  CriticDataset data;
  data.inputs.resize(400, 1);
  data.rewards.resize(400, 1);
  for (int i = 0; i < 400; ++i) {
    data.inputs(i, 0) = float(uniform(rng, -1, 1));
    data.rewards(i, 0) = std::sin(3 * data.inputs(i, 0)) * 0.4f + 0.5f;
  }
  EnsembleConfig c;
  c.members = 5;
  c.hidden_sizes = {32, 32};
  c.training.learning_rate = 3e-3;
  c.training.batch_size = 64;
  c.training.train_steps = 2000;
  const std::string dir = testing::TempDir() + "/ensemble_toy";
  std::filesystem::remove_all(dir);
  const std::vector<MlpF> members = train_ensemble(c, data, dir);
  std::vector<const MlpF*> pointers;
  for (const MlpF& m : members) pointers.push_back(&m);
  QEnsemble ensemble(pointers);
  ensemble.reserve(16, 1);
  MatrixF probe(5, 1);
  probe << -4, -0.5f, 0, 0.5f, 4;
  float mean[5], std[5];
  ensemble.evaluate(probe, mean, std, 0);
  const float inside = std::max({std[1], std[2], std[3]});
  EXPECT_GT(std[0], 2 * inside);
  EXPECT_GT(std[4], 2 * inside);
  EXPECT_NEAR(mean[2], 0.5f, 0.1f);
  EXPECT_THROW(QEnsemble({pointers[0]}), InvalidArgumentError);
}

}  // namespace
}  // namespace stap::nn
