#pragma once

/// @file
/// The dataset critic (reference §10.1): K = 8 Q-heads, each an MLP (96 + 4) → 256 → 256 → 1 on [Γ(s), a],
/// regressing the 0/1 label of the shards with MSE (each head its own loss and Adam on the same batch, as
/// the reference's multi-head critic); at use Q = clip(minₕ Qₕ, 0, 1) and the heads' spread is the
/// uncertainty. Deviations from the reference, each recorded in the model's manifest (training.deviations):
///   - a wall-clock budget (default 30 min) turned into a step count after a warm-up (training_budget.hpp)
///     instead of 3M steps (5M for place); epochs over a shuffled train split instead of sampling with
///     replacement; batch 512 and lr 3e-4 instead of 128 and 1e-4 (fewer, larger steps for the budget);
///   - a linear warm-up before the cosine decay;
///   - early stopping on the validation loss, and the best validation model kept, instead of the final one;
///   - MSE for pick too (the reference uses BCE with a sigmoid there): the rollout engine, SCOD and the
///     skill library consume identity-output critics whose clipped value is Q;
///   - the validation split is drawn by a hash of the scene seed over all shards instead of 4 separate shards.
/// Every eval_every steps: the validation loss, ECE and AUROC of clip(min Q), Brier and the mean head std,
/// into critic.csv (and the caller's after_evaluation, which draws the curves). Checkpoints are atomic; a
/// killed run resumes and ends with bit-identical weights.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_nn/adam.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_nn/skill_dataset.hpp"
#include "stap_nn/thread_pool.hpp"

namespace stap::nn {

inline constexpr const char* kDatasetCriticKind = "dataset_critic";

struct DatasetCriticConfig {
  int num_heads = 8;
  std::vector<int> hidden_sizes{256, 256};
  double init_gain = 1.0;
  double learning_rate = 3e-4;
  double final_learning_rate_fraction = 0.05;  ///< the cosine's floor, a share of learning_rate
  std::int64_t warmup_steps = 300;             ///< linear warm-up; the budget is planned at its end
  int batch_size = 512;
  double time_budget_s = 1800;  ///< 0: no budget (max_steps and max_epochs decide)
  std::int64_t max_steps = 0;   ///< 0: no cap
  double max_epochs = 40;
  std::int64_t eval_every = 2000;
  std::int64_t checkpoint_every = 2000;
  int patience = 6;                 ///< evaluations without improvement before stopping (0: never stop early)
  double min_improvement = 1e-5;    ///< a validation loss below best − this is an improvement
  double validation_fraction = 0.2; ///< the reference's 4 validation shards of 20
  std::int64_t max_validation_samples = 100000;
  int calibration_bins = 10;
  bool shuffle_other_objects = true;
  std::int64_t seed = 0;
  int num_threads = 2;

  template <class Archive>
  void serialize(Archive& a) {
    using config::Range;
    a.field("num_heads", num_heads, "Q-heads (min over them at use)", Range(1, 64));
    a.field("hidden_sizes", hidden_sizes, "hidden layer widths of every head", Range(1, 65536));
    a.field("init_gain", init_gain, "orthogonal initialisation gain", Range(1e-3, 10));
    a.field("learning_rate", learning_rate, "Adam learning rate after warm-up", Range(0, 1));
    a.field("final_learning_rate_fraction", final_learning_rate_fraction, "cosine floor, share of the rate",
            Range(0, 1));
    a.field("warmup_steps", warmup_steps, "linear learning-rate warm-up steps", Range(1, 1e9));
    a.field("batch_size", batch_size, "samples per update", Range(1, 1 << 20));
    a.field("time_budget_s", time_budget_s, "wall-clock budget of the training (0: none)", Range(0, 1e7));
    a.field("max_steps", max_steps, "step cap (0: none)", Range(0, 1e12));
    a.field("max_epochs", max_epochs, "epoch cap over the train split", Range(1e-6, 1e6));
    a.field("eval_every", eval_every, "validate every this many steps", Range(1, 1e12));
    a.field("checkpoint_every", checkpoint_every, "checkpoint every this many steps", Range(1, 1e12));
    a.field("patience", patience, "evaluations without improvement before stopping (0: off)", Range(0, 1e6));
    a.field("min_improvement", min_improvement, "validation-loss decrease that counts as improvement",
            Range(0, 1));
    a.field("validation_fraction", validation_fraction, "share of scenes held out", Range(0, 0.9));
    a.field("max_validation_samples", max_validation_samples, "validation samples evaluated", Range(1, 1e9));
    a.field("calibration_bins", calibration_bins, "equal-width bins of the ECE", Range(1, 1000));
    a.field("shuffle_other_objects", shuffle_other_objects, "re-shuffle the non-argument objects per encode");
    a.field("seed", seed, "seed of initialisation, epochs and shuffles", Range(0, 9.2e18));
    a.field("num_threads", num_threads, "threads (results do not depend on it)", Range(1, 256));
  }
  MlpArchitecture head_architecture() const;
};

/// One row of critic.csv.
struct CriticEvaluationRecord {
  std::int64_t step = 0;
  double epoch = 0;
  double learning_rate = 0;
  double train_loss = 0;  ///< mean over heads of the MSE, averaged since the previous row
  double validation_loss = 0;
  double validation_ece = 0;  ///< of clip(min Q)
  double validation_auroc = 0;
  double validation_brier = 0;
  double validation_head_std = 0;  ///< mean over samples of the heads' std
  double elapsed_s = 0;            ///< training wall time so far (over resumptions)
};

struct CriticTrainingProgress {
  std::int64_t step = 0;
  std::int64_t planned_steps = 0;  ///< 0 until planned
  double steps_per_second = 0;
  double train_loss = 0;
  const CriticEvaluationRecord* last = nullptr;
};

struct CriticTrainerOptions {
  std::string output_directory;  ///< checkpoint, critic.csv and critic.{safetensors,json} (created if missing)
  std::function<void(const CriticTrainingProgress&)> on_progress;  ///< every ~100 steps and at evaluations
  std::function<void(const std::vector<CriticEvaluationRecord>&)> after_evaluation;
  std::function<void(std::int64_t step)> after_step;  ///< tests stop runs here
  nlohmann::ordered_json training_notes = nlohmann::ordered_json::object();  ///< merged into manifest training
};

class DatasetCriticTrainer {
 public:
  /// `data` must outlive the trainer. @throws stap::ConfigError for a bad config; InvalidArgumentError for
  /// an empty train or validation split.
  DatasetCriticTrainer(DatasetCriticConfig config, const SkillDataset& data, CriticTrainerOptions options);
  ~DatasetCriticTrainer();

  /// Restores the checkpoint if there is one; the config may differ only in time_budget_s, max_steps, eval
  /// and checkpoint periods and num_threads once the plan is fixed. @throws FailedPreconditionError saying
  /// what differs; FileFormatError for a damaged checkpoint.
  bool resume();
  /// Trains until the plan, early stopping or `stop_at_step` (≥ 0); the end writes the model file.
  void train(std::int64_t stop_at_step = -1);

  bool finished() const { return !stop_reason_.empty(); }
  const std::string& stop_reason() const { return stop_reason_; }
  std::int64_t step() const { return step_; }
  std::int64_t planned_steps() const { return planned_steps_; }
  const std::vector<CriticEvaluationRecord>& history() const { return history_; }
  /// The best validation heads (the model written at the end).
  const std::vector<MlpF>& best_heads() const { return best_; }
  std::string checkpoint_path() const;
  std::string model_stem() const;  ///< <output_directory>/critic

 private:
  double update();
  CriticEvaluationRecord evaluate();
  void save_checkpoint();
  void finish(const std::string& reason);
  void write_csv() const;
  std::int64_t steps_per_epoch() const;
  std::int64_t step_cap() const;  ///< max_steps and max_epochs together

  DatasetCriticConfig config_;
  const SkillDataset& data_;
  CriticTrainerOptions options_;
  std::unique_ptr<ThreadPool> pool_;
  DatasetSplit split_;
  MatrixF validation_inputs_, validation_rewards_;
  std::vector<MlpF> heads_, best_;
  std::vector<Adam<float>> adam_;
  std::vector<MlpWorkspaceF> ws_;
  MatrixF batch_inputs_, batch_rewards_, gradient_;
  std::vector<Eigen::Index> epoch_order_;
  std::int64_t epoch_of_order_ = -1;
  std::int64_t step_ = 0, planned_steps_ = 0, best_step_ = -1;
  double best_loss_ = 0;
  int evaluations_since_best_ = 0;
  double loss_sum_ = 0;
  std::int64_t loss_count_ = 0;
  double elapsed_s_ = 0, eval_seconds_ = 0;
  std::string stop_reason_;
  std::vector<CriticEvaluationRecord> history_;
};

/// The critic model file: networks critic.0 … critic.<K−1>, kind "dataset_critic".
void save_dataset_critic(const std::string& stem, const std::vector<MlpF>& heads, const SkillEnvironmentInfo& info,
                         const nlohmann::ordered_json& training, const nlohmann::ordered_json& metrics);
/// Loads it, checked against the environment; returns the heads in order. @throws ModelMismatchError,
/// FileFormatError.
std::vector<MlpF> load_dataset_critic(const std::string& stem, const SkillEnvironmentInfo& info,
                                      ModelManifest* manifest = nullptr);

/// clip(minₕ Qₕ, 0, 1) and the heads' population std for critic inputs (rows × 100), in chunks.
void critic_heads_predict(const std::vector<MlpF>& heads, const MatrixF& inputs, std::vector<double>& q_min,
                          std::vector<double>& head_std, ThreadPool* pool = nullptr);

}  // namespace stap::nn
