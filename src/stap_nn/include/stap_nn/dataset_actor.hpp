#pragma once

/// @file
/// The dataset actor (reference §10.1): a tanh-Gaussian policy 96 → 256 → 256 → 8 (log σ in [−5, 2]) trained
/// SAC-style against the FROZEN dataset critic on the train split's states (other objects shuffled per
/// encode): loss mean_b [α·log π(ã|s) − minₕ Qₕ(s, ã)], learned temperature from α = 0.1 towards the target
/// entropy −4, Adam 1e-4, batch 128 (the reference's), constant learning rate. The critic never changes: its
/// gradients only flow into the action. Deviation: a wall-clock budget (default 15 min; planned into a step
/// count after a warm-up as the critic's, training_budget.hpp) with the reference's 250k steps as the cap.
///
/// Every eval_every steps a row of actor.csv: the training averages (loss, entropy, α, min Q at the sampled
/// actions) and, on the validation split's states, the mean clip(min Q) of the deterministic action
/// tanh(μ). The result is a SAC skill model file (<out>/sac.*: actor + critic.0 … critic.<K−1>) that
/// nn::SkillLibrary loads like the SAC pipeline's. Checkpoints are atomic; a killed run resumes bit-identically.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/sac.hpp"
#include "stap_nn/skill_dataset.hpp"

namespace stap::nn {

struct DatasetActorConfig {
  std::vector<int> hidden_sizes{256, 256};
  double log_std_min = -5.0;
  double log_std_max = 2.0;
  double init_gain = 1.0;
  double learning_rate = 1e-4;
  double temperature_learning_rate = 1e-4;
  double initial_temperature = 0.1;
  double target_entropy = -4.0;
  int batch_size = 128;
  double time_budget_s = 900;      ///< 0: none
  std::int64_t max_steps = 250000;  ///< the reference's step count (0: no cap; then a budget is needed)
  std::int64_t plan_after_steps = 300;
  std::int64_t eval_every = 5000;
  std::int64_t checkpoint_every = 5000;
  std::int64_t max_validation_samples = 20000;
  bool shuffle_other_objects = true;
  std::int64_t seed = 0;
  int num_threads = 2;

  template <class Archive>
  void serialize(Archive& a) {
    using config::Range;
    a.field("hidden_sizes", hidden_sizes, "actor hidden layer widths", Range(1, 65536));
    a.field("log_std_min", log_std_min, "lower end of log sigma", Range(-20, 10));
    a.field("log_std_max", log_std_max, "upper end of log sigma", Range(-20, 10));
    a.field("init_gain", init_gain, "orthogonal initialisation gain", Range(1e-3, 10));
    a.field("learning_rate", learning_rate, "Adam learning rate of the actor", Range(0, 1));
    a.field("temperature_learning_rate", temperature_learning_rate, "Adam learning rate of log alpha", Range(0, 1));
    a.field("initial_temperature", initial_temperature, "initial alpha", Range(1e-8, 1e3));
    a.field("target_entropy", target_entropy, "target entropy", Range(-1e3, 1e3));
    a.field("batch_size", batch_size, "states per update", Range(1, 1 << 20));
    a.field("time_budget_s", time_budget_s, "wall-clock budget (0: none)", Range(0, 1e7));
    a.field("max_steps", max_steps, "step cap (0: none)", Range(0, 1e12));
    a.field("plan_after_steps", plan_after_steps, "steps timed before the budget is planned", Range(1, 1e9));
    a.field("eval_every", eval_every, "evaluate every this many steps", Range(1, 1e12));
    a.field("checkpoint_every", checkpoint_every, "checkpoint every this many steps", Range(1, 1e12));
    a.field("max_validation_samples", max_validation_samples, "validation states evaluated", Range(1, 1e9));
    a.field("shuffle_other_objects", shuffle_other_objects, "re-shuffle the non-argument objects per encode");
    a.field("seed", seed, "seed of initialisation, batches and noise", Range(0, 9.2e18));
    a.field("num_threads", num_threads, "threads (results do not depend on it)", Range(1, 256));
  }
};

struct ActorEvaluationRecord {
  std::int64_t step = 0;
  double actor_loss = 0;   ///< averages since the previous row
  double entropy = 0;
  double temperature = 0;
  double train_q = 0;      ///< min Q at the sampled actions
  double validation_q = 0;  ///< mean clip(min Q) at tanh(μ) on validation states
  double elapsed_s = 0;
};

struct ActorTrainerOptions {
  std::string output_directory;  ///< checkpoint, actor.csv, sac.{safetensors,json}
  std::function<void(std::int64_t step, std::int64_t planned, double steps_per_second)> on_progress;
  std::function<void(const std::vector<ActorEvaluationRecord>&)> after_evaluation;
  std::function<void(std::int64_t step)> after_step;
  nlohmann::ordered_json training_notes = nlohmann::ordered_json::object();
};

class DatasetActorTrainer {
 public:
  /// `critic_heads` are copied (and never trained); `data` must outlive the trainer.
  /// @throws stap::ConfigError; InvalidArgumentError for no heads or an empty split.
  DatasetActorTrainer(DatasetActorConfig config, const SkillDataset& data, const std::vector<MlpF>& critic_heads,
                      ActorTrainerOptions options);
  ~DatasetActorTrainer();

  bool resume();
  void train(std::int64_t stop_at_step = -1);

  bool finished() const { return finished_; }
  std::int64_t step() const { return step_; }
  std::int64_t planned_steps() const { return planned_steps_; }
  SacAgent& agent() { return *agent_; }
  const std::vector<ActorEvaluationRecord>& history() const { return history_; }
  std::string checkpoint_path() const;
  std::string model_stem() const;  ///< <output_directory>/sac
  /// Mean clip(min Q) at the deterministic actions on the validation states.
  double validation_q();
  /// The validation states (policy order, shuffled once), for callers' own measurements.
  const MatrixF& validation_states() const { return validation_states_; }

 private:
  void update();
  void evaluate_row();
  void save_checkpoint();
  void finish();
  void write_csv() const;
  SacConfig sac_config() const;

  DatasetActorConfig config_;
  const SkillDataset& data_;
  ActorTrainerOptions options_;
  std::unique_ptr<SacAgent> agent_;
  DatasetSplit split_;
  MatrixF validation_states_, batch_states_, noise_, actions_, q_;
  std::int64_t step_ = 0, planned_steps_ = 0;
  double sums_[4] = {0, 0, 0, 0};  // loss, entropy, temperature, q
  std::int64_t count_ = 0;
  double elapsed_s_ = 0, eval_seconds_ = 0;
  bool finished_ = false;
  std::vector<ActorEvaluationRecord> history_;
};

}  // namespace stap::nn
