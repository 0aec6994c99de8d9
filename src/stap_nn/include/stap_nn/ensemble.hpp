#pragma once

/// @file
/// The deep-ensemble alternative to SCOD (Lakshminarayanan et al. 2017): M independently initialised
/// critics, each regressing the reward of the skill's replay buffer with MSE on its own minibatch stream;
/// Q's mean and std are those of the members' clipped outputs. Members are stored as one model file
/// (kind "critic_ensemble", networks "member.<m>"), small enough to ship (1.5 MB per skill with M = 4).
/// The std is taken over the raw outputs: far from the data the members often all saturate past 0 or 1,
/// and clipping first would hide exactly the disagreement that flags such inputs.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_nn/critic_data.hpp"
#include "stap_nn/regression_trainer.hpp"
#include "stap_nn/rollout.hpp"

namespace stap::nn {

inline constexpr const char* kEnsembleKind = "critic_ensemble";

struct EnsembleConfig {
  int members = 4;
  std::vector<int> hidden_sizes{256, 256};
  std::int64_t num_samples = 100000;  ///< transitions drawn from the replay buffer
  RegressionConfig training{1e-4, 256, 20000, 500, 5000, 5000, 0, 1};

  template <class Archive>
  void serialize(Archive& a) {
    using config::Range;
    a.field("members", members, "ensemble size", Range(2, 64));
    a.field("hidden_sizes", hidden_sizes, "hidden layer widths", Range(1, 65536));
    a.field("num_samples", num_samples, "transitions drawn from the replay buffer", Range(1, 1e9));
    a.field("training", training, "optimisation and schedule of each member (member m uses seed + m)");
  }
};

/// Q mean and std over the members (not owned).
class QEnsemble : public QUncertainty {
 public:
  /// @throws stap::InvalidArgumentError for fewer than two members or members of different input sizes.
  explicit QEnsemble(std::vector<const MlpF*> members);
  ~QEnsemble() override;
  int input_size() const override;
  void reserve(Eigen::Index max_rows, int num_workers) override;
  /// mean of clamp(Q_m, 0, 1) and population std of Q_m.
  void evaluate(const ConstRowMatrixRef<float>& inputs, float* mean, float* std, int worker) override;

 private:
  std::vector<const MlpF*> members_;
  std::vector<std::vector<MlpWorkspaceF>> workspaces_;  // [worker][member]
};

/// Trains the members on `data` (each resumable from `output_directory`, created if missing) and returns
/// them. `on_progress(member, progress)` reports each member's training.
std::vector<MlpF> train_ensemble(const EnsembleConfig& config, const CriticDataset& data,
                                 const std::string& output_directory,
                                 const std::function<void(int, const RegressionProgress&)>& on_progress = {});

}  // namespace stap::nn
