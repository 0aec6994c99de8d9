#pragma once

/// @file
/// Soft actor-critic for single-step skills (reference §5.1; DESIGN §5). An episode is one primitive
/// execution, so the discount is 0 and the critics regress the binary reward:
///   critic loss  Σₕ mean_b (Qₕ(s, a) − r)²                           (MSE, twin critics)
///   actor loss   mean_b [ α·log π(ã|s) − minₕ Qₕ(s, ã) ],  ã ~ π(·|s)  (reparameterised tanh-Gaussian)
///   temperature  mean_b [ α·(−log π(ã|s) − H̄) ] with respect to log α   (learned, α₀ = 0.1, H̄ = −4)
/// One update runs the critics first, then the actor against the updated critics, then the temperature, each
/// with its own Adam (lr 1e-4). At use, Q = clip(minₕ Qₕ, 0, 1).
///
/// SacTrainer runs the reference schedule on a stap::SkillEnvironment: heuristic warm-up episodes, then
/// per step one episode with the stochastic policy plus one update; evaluation on a fixed set of episodes;
/// CSV logs; atomic checkpoints (networks, optimisers, temperature, random state, replay buffer, step,
/// history) from which a killed run resumes and produces the same numbers as an uninterrupted one.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_core/environment.hpp"
#include "stap_nn/adam.hpp"
#include "stap_nn/json_values.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/replay_buffer.hpp"
#include "stap_nn/squashed_gaussian.hpp"
#include "stap_nn/thread_pool.hpp"

namespace stap::nn {

/// SAC hyper-parameters and schedule; defaults are the reference's (configs/pybullet/agents/single_stage/
/// sac_mse.yaml, trainers/agent/agent_light.yaml).
struct SacConfig {
  std::vector<int> actor_hidden_sizes{256, 256};
  std::vector<int> critic_hidden_sizes{256, 256};
  int num_critics = 2;
  double log_std_min = -5.0;
  double log_std_max = 2.0;
  double init_gain = 1.0;
  double actor_learning_rate = 1e-4;
  double critic_learning_rate = 1e-4;
  double temperature_learning_rate = 1e-4;
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  double adam_epsilon = 1e-8;
  double initial_temperature = 0.1;
  double target_entropy = -4.0;
  double max_grad_norm = 0.0;
  int batch_size = 1024;
  std::int64_t replay_capacity = 200000;
  std::int64_t warmup_episodes = 1000;
  std::int64_t train_steps = 200000;
  std::int64_t eval_every = 1000;
  int eval_episodes = 100;
  std::int64_t checkpoint_every = 50000;
  std::int64_t log_every = 100;
  bool shuffle_other_objects = true;
  std::int64_t seed = 0;
  int num_threads = 1;

  template <class Archive>
  void serialize(Archive& a) {
    using config::Range;
    a.field("actor_hidden_sizes", actor_hidden_sizes, "actor MLP hidden layer widths", Range(1, 65536));
    a.field("critic_hidden_sizes", critic_hidden_sizes, "critic MLP hidden layer widths", Range(1, 65536));
    a.field("num_critics", num_critics, "number of Q-functions (min over them)", Range(1, 16));
    a.field("log_std_min", log_std_min, "lower end of the actor's log sigma range", Range(-20, 10));
    a.field("log_std_max", log_std_max, "upper end of the actor's log sigma range", Range(-20, 10));
    a.field("init_gain", init_gain, "orthogonal initialisation gain", Range(1e-3, 10));
    a.field("actor_learning_rate", actor_learning_rate, "Adam learning rate of the actor", Range(0, 1));
    a.field("critic_learning_rate", critic_learning_rate, "Adam learning rate of the critics", Range(0, 1));
    a.field("temperature_learning_rate", temperature_learning_rate, "Adam learning rate of log alpha", Range(0, 1));
    a.field("adam_beta1", adam_beta1, "Adam beta1", Range(0, 0.999999));
    a.field("adam_beta2", adam_beta2, "Adam beta2", Range(0, 0.999999999));
    a.field("adam_epsilon", adam_epsilon, "Adam epsilon", Range(0, 1));
    a.field("initial_temperature", initial_temperature, "initial entropy temperature alpha", Range(1e-8, 1e3));
    a.field("target_entropy", target_entropy, "target entropy of the policy", Range(-1e3, 1e3));
    a.field("max_grad_norm", max_grad_norm, "clip the critics' (jointly) and the actor's gradient norms (0: off)",
            Range(0, 1e9));
    a.field("batch_size", batch_size, "transitions per update", Range(1, 1 << 20));
    a.field("replay_capacity", replay_capacity, "replay buffer capacity", Range(1, 1e9));
    a.field("warmup_episodes", warmup_episodes, "episodes with heuristic actions before training",
            Range(0, 1e9));
    a.field("train_steps", train_steps, "training steps (one episode + one update each)", Range(0, 1e12));
    a.field("eval_every", eval_every, "evaluate every this many steps (0: only at the end)", Range(0, 1e12));
    a.field("eval_episodes", eval_episodes, "episodes per evaluation", Range(0, 1e7));
    a.field("checkpoint_every", checkpoint_every, "checkpoint every this many steps (0: only at the end)",
            Range(0, 1e12));
    a.field("log_every", log_every, "write a training log row every this many steps", Range(1, 1e12));
    a.field("shuffle_other_objects", shuffle_other_objects,
            "re-shuffle the non-argument objects of every sampled state (as the reference encoder)");
    a.field("seed", seed, "seed of the whole run (initialisation, episodes, sampling)", Range(0, 9.2e18));
    a.field("num_threads", num_threads, "threads for the network computations (results do not depend on it)",
            Range(1, 256));
  }

  /// @throws stap::ConfigError for inconsistent values (log_std_min ≥ log_std_max, …).
  void validate() const;
  MlpArchitecture actor_architecture() const;
  MlpArchitecture critic_architecture() const;
};

struct SacUpdateMetrics {
  double critic_loss = 0;       ///< Σₕ MSE
  double actor_loss = 0;
  double temperature = 0;       ///< α used in this update (before its own step)
  double entropy = 0;           ///< −mean log π of the sampled actions
  double q_mean = 0;            ///< mean minₕ Qₕ at the sampled actions
  double critic_grad_norm = 0;  ///< before clipping, all critics together
  double actor_grad_norm = 0;
};

/// The networks, optimisers and temperature of SAC, and its losses with hand-written gradients. The scalar
/// is float for use; double exists for the gradient checks.
template <typename Scalar>
class SacAgentT {
 public:
  using Matrix = RowMatrix<Scalar>;

  /// Orthogonally initialised networks from `init_seed`. @throws stap::ConfigError for a bad config.
  SacAgentT(const SacConfig& config, std::uint64_t init_seed);

  const SacConfig& config() const { return config_; }
  int num_critics() const { return static_cast<int>(critics_.size()); }
  Mlp<Scalar>& actor() { return actor_; }
  const Mlp<Scalar>& actor() const { return actor_; }
  Mlp<Scalar>& critic(int h) { return critics_[static_cast<std::size_t>(h)]; }
  const Mlp<Scalar>& critic(int h) const { return critics_[static_cast<std::size_t>(h)]; }
  Adam<Scalar>& actor_optimizer() { return actor_adam_; }
  Adam<Scalar>& critic_optimizer(int h) { return critic_adam_[static_cast<std::size_t>(h)]; }
  Adam<Scalar>& temperature_optimizer() { return temperature_adam_; }
  const Adam<Scalar>& actor_optimizer() const { return actor_adam_; }
  const Adam<Scalar>& critic_optimizer(int h) const { return critic_adam_[static_cast<std::size_t>(h)]; }
  const Adam<Scalar>& temperature_optimizer() const { return temperature_adam_; }
  Scalar log_temperature() const { return log_alpha_[0]; }
  Scalar temperature() const { return std::exp(log_alpha_[0]); }
  void set_log_temperature(Scalar value) { log_alpha_[0] = value; }
  ThreadPool* pool() const { return pool_.get(); }

  /// Σₕ mean_b (Qₕ([s, a]) − r)²; with `gradients`, each critic's gradients() get its part's gradient.
  /// states B × 96, actions B × 4, rewards B × 1.
  Scalar critic_loss(const ConstRowMatrixRef<Scalar>& states, const ConstRowMatrixRef<Scalar>& actions,
                     const ConstRowMatrixRef<Scalar>& rewards, bool gradients);

  struct ActorLoss {
    Scalar loss = 0;
    Scalar mean_log_prob = 0;
    Scalar mean_q = 0;
    Scalar log_temperature_gradient = 0;  ///< ∂/∂log α of the temperature loss
  };
  /// The actor loss at ã = tanh(μ + σ·noise) (noise B × 4); with `gradients`, the actor's gradients() get
  /// ∂loss/∂θ (the critics' parameter gradients are not touched).
  ActorLoss actor_loss(const ConstRowMatrixRef<Scalar>& states, const ConstRowMatrixRef<Scalar>& noise,
                       bool gradients);

  /// One update of critics, actor and temperature on a batch; draws the actor's noise from `rng`.
  SacUpdateMetrics update(const ConstRowMatrixRef<Scalar>& states, const ConstRowMatrixRef<Scalar>& actions,
                          const ConstRowMatrixRef<Scalar>& rewards, Rng& rng);
  template <class Batch>
  SacUpdateMetrics update(const Batch& batch, Rng& rng) {
    return update(batch.states, batch.actions, batch.rewards, rng);
  }

  /// Policy actions for B × 96 states into `actions` (B × 4): tanh(μ) when deterministic, else a sample
  /// (noise from *rng, which must then be non-null).
  void act(const ConstRowMatrixRef<Scalar>& states, bool deterministic, Rng* rng, Matrix& actions);
  ActionVector act(const StateVector& state, bool deterministic, Rng* rng);
  /// clip(minₕ Qₕ([s, a]), 0, 1) into `q` (B × 1).
  void q_values(const ConstRowMatrixRef<Scalar>& states, const ConstRowMatrixRef<Scalar>& actions, Matrix& q);

  /// Networks by their model-file names: "actor", "critic.0", "critic.1", …
  std::vector<std::pair<std::string, const Mlp<Scalar>*>> named_networks() const;

 private:
  void build_critic_input(const ConstRowMatrixRef<Scalar>& states, const ConstRowMatrixRef<Scalar>& actions,
                          Matrix& out) const;

  SacConfig config_;
  std::unique_ptr<ThreadPool> pool_;
  Mlp<Scalar> actor_;
  std::vector<Mlp<Scalar>> critics_;
  Adam<Scalar> actor_adam_;
  std::vector<Adam<Scalar>> critic_adam_;
  Adam<Scalar> temperature_adam_;
  ColVector<Scalar> log_alpha_;
  ColVector<Scalar> log_alpha_gradient_;
  SquashedGaussian<Scalar> head_;
  SquashedGaussian<Scalar> act_head_;
  // Workspaces: training and inference are kept apart so that acting between updates changes nothing.
  MlpWorkspace<Scalar> actor_ws_, act_ws_;
  std::vector<MlpWorkspace<Scalar>> critic_ws_, q_ws_;
  Matrix critic_input_, q_input_, output_gradient_, action_gradient_, log_prob_gradient_, noise_, q_min_, act_noise_;
  std::vector<int> argmin_;
};

using SacAgent = SacAgentT<float>;
extern template class SacAgentT<float>;
extern template class SacAgentT<double>;

// ---- model files ------------------------------------------------------------------------------------------------

/// What a SAC skill model must match in this build: kind "sac_skill", the environment's skill, layout,
/// normalisation and preset, and the config's architectures.
ModelExpectations sac_model_expectations(const SacConfig& config, const SkillEnvironmentInfo& environment);
/// Saves the actor and critics as a model (kind "sac_skill"); the manifest's settings record the actor head
/// (log σ range, tanh squashing) and the critic rule (min over heads, clipped to [0, 1]).
void save_sac_model(const std::string& stem, const SacAgent& agent, const SkillEnvironmentInfo& environment,
                    const Json& training, const Json& metrics);
/// Loads a SAC skill model into `agent` (its config fixes the architectures; the file's log σ range must
/// equal the config's). @throws ModelMismatchError, FileFormatError.
ModelManifest load_sac_model(const std::string& stem, const SkillEnvironmentInfo& environment, SacAgent& agent);

// ---- trainer ---------------------------------------------------------------------------------------------------

/// One row of train.csv: averages over the steps since the previous row.
struct TrainingRecord {
  std::int64_t step = 0;
  std::int64_t episodes = 0;  ///< episodes so far, warm-up included
  double critic_loss = 0;
  double actor_loss = 0;
  double temperature = 0;
  double entropy = 0;
  double q_mean = 0;
  double collect_success_rate = 0;  ///< success rate of the episodes the stochastic policy collected
  bool operator==(const TrainingRecord& o) const;
};

/// One row of eval.csv: the deterministic policy on the fixed evaluation episodes.
struct EvaluationRecord {
  std::int64_t step = 0;
  int episodes = 0;
  double success_rate = 0;
  double mean_q = 0;             ///< mean clip(min Q) at the actions taken
  double calibration_error = 0;  ///< |mean_q − success_rate|
  double brier = 0;              ///< mean (Q − reward)²
  bool operator==(const EvaluationRecord& o) const;
};

struct TrainingProgress {
  std::string phase;  ///< "warmup", "train", "done"
  std::int64_t step = 0;
  std::int64_t total_steps = 0;
  std::int64_t episodes = 0;
  double steps_per_second = 0;  ///< this process's rate in the current phase
  double eta_seconds = 0;
  const TrainingRecord* last_record = nullptr;
  const EvaluationRecord* last_evaluation = nullptr;
};

struct SacTrainerOptions {
  /// Where checkpoint.safetensors, train.csv, eval.csv, model.{safetensors,json} and replay.safetensors go
  /// (created if missing).
  std::string output_directory;
  /// Save the replay buffer at the end (it trains the dynamics models).
  bool save_replay_buffer = true;
  /// Called at the end of warm-up, every log_every steps and at the end.
  std::function<void(const TrainingProgress&)> on_progress;
  /// Called after every training step (tests use it to kill the process at a chosen step).
  std::function<void(std::int64_t step)> after_step;
  /// Called after every checkpoint written.
  std::function<void(std::int64_t step)> after_checkpoint;
  /// Called once training reaches train_steps, before the model is written; what it returns goes into the
  /// manifest's metrics as "test" (e.g. evaluate_skill on held-out episodes). Rerun on every finish.
  std::function<Json(SacAgent& agent)> final_metrics;
  /// Keys merged into the manifest's "training" object (e.g. the environment's config, the deviations
  /// from the reference hyper-parameters).
  Json training_notes = Json::object();
};

class SacTrainer {
 public:
  /// @throws stap::ConfigError for a bad config; FileFormatError if the output directory cannot be made.
  SacTrainer(SacConfig config, SkillEnvironment& environment, SacTrainerOptions options);
  ~SacTrainer();

  /// Restores the checkpoint in the output directory if there is one and returns true. The saved config must
  /// equal this one except train_steps, checkpoint_every, log_every and num_threads, and the environment
  /// must be the same kind; the CSV logs are rewritten from the saved history.
  /// @throws stap::FailedPreconditionError saying what differs; FileFormatError for a damaged checkpoint.
  bool resume();

  /// Runs the warm-up (unless done) and training up to config.train_steps or `stop_at_step` (≥ 0), whichever
  /// comes first. Reaching train_steps also evaluates (if the last step did not), checkpoints, and writes
  /// the model and the replay buffer.
  void train(std::int64_t stop_at_step = -1);

  /// The deterministic policy on the fixed evaluation episodes (does not change the training state).
  EvaluationRecord evaluate(int episodes);

  std::int64_t step() const { return step_; }
  std::int64_t episodes() const { return episodes_; }
  bool warmup_done() const { return warmup_done_; }
  const SacConfig& config() const { return config_; }
  SacAgent& agent() { return *agent_; }
  const ReplayBuffer& replay_buffer() const { return replay_; }
  const std::vector<TrainingRecord>& training_log() const { return training_log_; }
  const std::vector<EvaluationRecord>& evaluations() const { return evaluations_; }
  std::string checkpoint_path() const;
  std::string model_stem() const;

  /// Writes the checkpoint now (atomically).
  void save_checkpoint();

 private:
  struct Accumulator {
    double critic_loss = 0, actor_loss = 0, temperature = 0, entropy = 0, q_mean = 0, successes = 0;
    std::int64_t updates = 0, collected = 0;
  };
  void run_warmup();
  void run_step();
  void finish();
  void record_training_row();
  void append_csv(const std::string& file, const std::string& line);
  void rewrite_csvs();
  void report(const std::string& phase, double rate, std::int64_t total, std::int64_t done);

  SacConfig config_;
  SkillEnvironment& environment_;
  SkillEnvironmentInfo info_;
  SacTrainerOptions options_;
  std::unique_ptr<SacAgent> agent_;
  ReplayBuffer replay_;
  Rng rng_;
  SacBatch batch_;
  std::int64_t step_ = 0;
  std::int64_t episodes_ = 0;
  bool warmup_done_ = false;
  Accumulator accumulator_;
  std::vector<TrainingRecord> training_log_;
  std::vector<EvaluationRecord> evaluations_;
};

}  // namespace stap::nn
