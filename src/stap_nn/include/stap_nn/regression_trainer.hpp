#pragma once

/// @file
/// Supervised MSE regression of one MLP on a fixed dataset — what the dynamics models (residual targets)
/// and the critic ensembles (reward targets) need. Uniform minibatches with replacement, Adam, progress with
/// an ETA, CSV logs (train.csv, eval.csv) and atomic checkpoints (parameters, Adam state, random state,
/// history) from which a killed run resumes and produces the same numbers as an uninterrupted one.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_nn/adam.hpp"
#include "stap_nn/json_values.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/thread_pool.hpp"

namespace stap::nn {

struct RegressionConfig {
  double learning_rate = 5e-4;  ///< reference dynamics_iter-0.75M.yaml
  int batch_size = 128;         ///< reference: 512 over four skills
  std::int64_t train_steps = 750000;
  std::int64_t log_every = 500;
  std::int64_t eval_every = 10000;        ///< 0: only at the end
  std::int64_t checkpoint_every = 10000;  ///< 0: only at the end
  std::int64_t seed = 0;
  int num_threads = 1;

  template <class Archive>
  void serialize(Archive& a) {
    using config::Range;
    a.field("learning_rate", learning_rate, "Adam learning rate", Range(0, 1));
    a.field("batch_size", batch_size, "samples per update", Range(1, 1 << 20));
    a.field("train_steps", train_steps, "gradient steps", Range(0, 1e12));
    a.field("log_every", log_every, "write a train.csv row every this many steps", Range(1, 1e12));
    a.field("eval_every", eval_every, "evaluate every this many steps (0: only at the end)", Range(0, 1e12));
    a.field("checkpoint_every", checkpoint_every, "checkpoint every this many steps (0: only at the end)",
            Range(0, 1e12));
    a.field("seed", seed, "seed of the minibatch sampling", Range(0, 9.2e18));
    a.field("num_threads", num_threads, "threads (results do not depend on it)", Range(1, 256));
  }
};

struct RegressionProgress {
  std::int64_t step = 0;
  std::int64_t total_steps = 0;
  double loss = 0;  ///< mean training loss since the previous report
  double steps_per_second = 0;
  double eta_seconds = 0;
};

struct RegressionTrainerOptions {
  /// Where <name>.checkpoint.safetensors, <name>.train.csv and <name>.eval.csv go (must exist).
  std::string output_directory;
  std::string name = "model";
  /// Called every log_every steps and at the end.
  std::function<void(const RegressionProgress&)> on_progress;
  /// Called every eval_every steps and at the end; its numbers (a flat JSON object) become an eval.csv row.
  std::function<Json(const MlpF&)> evaluate;
  /// Whatever identifies the run besides the config (data size, skill, …): resume refuses a different one.
  Json identity = Json::object();
};

class RegressionTrainer {
 public:
  /// `network` (initialised, not owned) is trained on inputs → targets (same row count ≥ 1, widths equal
  /// to its input and output sizes; not copied: they must outlive the trainer).
  /// @throws stap::InvalidArgumentError on a shape mismatch or an empty dataset.
  RegressionTrainer(RegressionConfig config, MlpF& network, const MatrixF& inputs, const MatrixF& targets,
                    RegressionTrainerOptions options);

  /// Restores the checkpoint if there is one and returns true; the config may differ only in train_steps,
  /// log/eval/checkpoint periods and num_threads. @throws stap::FailedPreconditionError saying what
  /// differs; FileFormatError for a damaged checkpoint.
  bool resume();

  /// Trains up to train_steps (or `stop_at_step` ≥ 0, whichever is first); reaching train_steps evaluates
  /// and checkpoints.
  void train(std::int64_t stop_at_step = -1);

  std::int64_t step() const { return step_; }
  /// The latest evaluation (empty object before the first).
  const Json& last_evaluation() const { return last_evaluation_; }
  std::string checkpoint_path() const;
  void save_checkpoint();

 private:
  double update();
  void evaluate_now();
  void append(const std::string& file, const std::string& header, const std::string& line);

  RegressionConfig config_;
  MlpF& net_;
  const MatrixF& inputs_;
  const MatrixF& targets_;
  RegressionTrainerOptions options_;
  std::unique_ptr<ThreadPool> pool_;
  Adam<float> adam_;
  Rng rng_;
  MlpWorkspaceF ws_;
  MatrixF batch_inputs_, batch_targets_, output_gradient_;
  std::int64_t step_ = 0;
  double loss_sum_ = 0;
  std::int64_t loss_count_ = 0;
  std::vector<std::string> train_rows_, eval_rows_;
  std::string eval_header_;
  Json last_evaluation_ = Json::object();
};

}  // namespace stap::nn
