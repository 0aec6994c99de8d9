#include "stap_nn/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "stap_core/errors.hpp"

namespace stap::nn {

QEnsemble::QEnsemble(std::vector<const MlpF*> members) : members_(std::move(members)) {
  if (members_.size() < 2) throw InvalidArgumentError("an ensemble needs at least two members");
  for (const MlpF* m : members_) {
    if (m == nullptr || m->architecture().input_size != members_[0]->architecture().input_size ||
        m->architecture().output_size != 1) {
      throw InvalidArgumentError("ensemble members must be single-output MLPs of one input size");
    }
  }
}

QEnsemble::~QEnsemble() = default;

int QEnsemble::input_size() const { return members_[0]->architecture().input_size; }

void QEnsemble::reserve(Eigen::Index max_rows, int num_workers) {
  if (static_cast<int>(workspaces_.size()) < num_workers) workspaces_.resize(static_cast<std::size_t>(num_workers));
  for (auto& w : workspaces_) {
    w.resize(members_.size());
    for (std::size_t m = 0; m < members_.size(); ++m) w[m].reserve(members_[m]->architecture(), max_rows, 1);
  }
}

void QEnsemble::evaluate(const ConstRowMatrixRef<float>& inputs, float* mean, float* std, int worker) {
  auto& w = workspaces_[static_cast<std::size_t>(worker)];
  for (std::size_t m = 0; m < members_.size(); ++m) members_[m]->forward(inputs, w[m], nullptr);
  const double M = double(members_.size());
  for (Eigen::Index r = 0; r < inputs.rows(); ++r) {
    double clipped = 0, sum = 0, squares = 0;
    for (std::size_t m = 0; m < members_.size(); ++m) {
      const double q = w[m].output()(r, 0);
      clipped += std::clamp(q, 0.0, 1.0);
      sum += q;
      squares += q * q;
    }
    const double mu = sum / M;
    mean[r] = static_cast<float>(clipped / M);
    std[r] = static_cast<float>(std::sqrt(std::max(0.0, squares / M - mu * mu)));
  }
}

std::vector<MlpF> train_ensemble(const EnsembleConfig& config, const CriticDataset& data,
                                 const std::string& output_directory,
                                 const std::function<void(int, const RegressionProgress&)>& on_progress) {
  std::filesystem::create_directories(output_directory);
  MlpArchitecture a;
  a.input_size = static_cast<int>(data.inputs.cols());
  a.hidden_sizes = config.hidden_sizes;
  a.output_size = 1;
  std::vector<MlpF> members;
  for (int m = 0; m < config.members; ++m) {
    members.emplace_back(a);
    Rng init(derive_seed(static_cast<std::uint64_t>(config.training.seed), 17, static_cast<std::uint64_t>(m)));
    members.back().initialize_orthogonal(init);
    RegressionConfig c = config.training;
    c.seed = config.training.seed + m;
    RegressionTrainerOptions o;
    o.output_directory = output_directory;
    o.name = "member." + std::to_string(m);
    if (on_progress) o.on_progress = [&, m](const RegressionProgress& p) { on_progress(m, p); };
    o.identity["samples"] = static_cast<std::int64_t>(data.inputs.rows());
    RegressionTrainer trainer(c, members.back(), data.inputs, data.rewards, o);
    trainer.resume();
    trainer.train();
  }
  return members;
}

}  // namespace stap::nn
