#include "stap_nn/dataset_critic.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>

#include "stap_core/errors.hpp"
#include "stap_nn/build_info.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/json_config.hpp"
#include "stap_nn/network_checkpoint.hpp"
#include "stap_nn/safetensors.hpp"
#include "stap_nn/skill_evaluation.hpp"
#include "stap_nn/skill_model.hpp"
#include "stap_nn/training_budget.hpp"

namespace stap::nn {

namespace {

using OJson = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

constexpr const char* kCheckpointFormat = "stap.dataset_critic_checkpoint";
// Seed streams (derive_seed(seed, stream, i)).
constexpr std::uint64_t kInitStream = 34, kEpochStream = 35, kShuffleStream = 36, kValidationStream = 33,
                        kValidationPickStream = 32;
// Keys that may change between a run and its resumption (once the plan is fixed, none of them changes the
// result; eval/checkpoint periods change only when rows and checkpoints are written).
const std::set<std::string> kResumableKeys = {"time_budget_s", "max_steps", "checkpoint_every", "num_threads"};

OJson to_json(const CriticEvaluationRecord& r) {
  return {{"step", r.step},
          {"epoch", r.epoch},
          {"learning_rate", r.learning_rate},
          {"train_loss", r.train_loss},
          {"validation_loss", r.validation_loss},
          {"validation_ece", r.validation_ece},
          {"validation_auroc", r.validation_auroc},
          {"validation_brier", r.validation_brier},
          {"validation_head_std", r.validation_head_std},
          {"elapsed_s", r.elapsed_s}};
}

double number(const OJson& j, const char* key) {
  const OJson& v = j.at(key);
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

CriticEvaluationRecord record_from_json(const OJson& j) {
  CriticEvaluationRecord r;
  r.step = j.at("step").get<std::int64_t>();
  r.epoch = number(j, "epoch");
  r.learning_rate = number(j, "learning_rate");
  r.train_loss = number(j, "train_loss");
  r.validation_loss = number(j, "validation_loss");
  r.validation_ece = number(j, "validation_ece");
  r.validation_auroc = number(j, "validation_auroc");
  r.validation_brier = number(j, "validation_brier");
  r.validation_head_std = number(j, "validation_head_std");
  r.elapsed_s = number(j, "elapsed_s");
  return r;
}

// The heads' raw outputs for every row of `inputs` (rows × K), in chunks that bound the workspaces.
MatrixF head_outputs(const std::vector<MlpF>& heads, const MatrixF& inputs, ThreadPool* pool) {
  constexpr Eigen::Index kChunk = 4096;
  MatrixF out(inputs.rows(), static_cast<Eigen::Index>(heads.size()));
  MlpWorkspaceF ws;
  for (Eigen::Index begin = 0; begin < inputs.rows(); begin += kChunk) {
    const Eigen::Index rows = std::min(kChunk, inputs.rows() - begin);
    for (std::size_t h = 0; h < heads.size(); ++h) {
      heads[h].forward(inputs.middleRows(begin, rows), ws, pool);
      out.block(begin, static_cast<Eigen::Index>(h), rows, 1) = ws.output();
    }
  }
  return out;
}

// A fingerprint of the data a run trains on: resumption refuses other data.
OJson data_identity(const SkillDataset& d) {
  return {{"samples", d.size()},
          {"successes", d.successes()},
          {"skill", d.environment.skill},
          {"rewards_fnv1a64", fnv1a64_hex(d.rewards.data(), sizeof(float) * static_cast<std::size_t>(d.size()))},
          {"scene_seeds_fnv1a64", fnv1a64_hex(d.scene_seeds.data(), sizeof(std::uint64_t) * d.scene_seeds.size())},
          {"actions_fnv1a64", fnv1a64_hex(d.actions.data(), sizeof(float) * static_cast<std::size_t>(d.actions.size()))}};
}

}  // namespace

MlpArchitecture DatasetCriticConfig::head_architecture() const {
  MlpArchitecture a;
  a.input_size = kStateDimension + kActionDimension;
  a.hidden_sizes = hidden_sizes;
  a.output_size = 1;
  return a;
}

void critic_heads_predict(const std::vector<MlpF>& heads, const MatrixF& inputs, std::vector<double>& q_min,
                          std::vector<double>& head_std, ThreadPool* pool) {
  if (heads.empty()) throw InvalidArgumentError("critic_heads_predict: no heads");
  const MatrixF q = head_outputs(heads, inputs, pool);
  q_min.resize(static_cast<std::size_t>(q.rows()));
  head_std.resize(static_cast<std::size_t>(q.rows()));
  for (Eigen::Index r = 0; r < q.rows(); ++r) {
    const double mean = q.row(r).cast<double>().mean();
    q_min[static_cast<std::size_t>(r)] = std::clamp(static_cast<double>(q.row(r).minCoeff()), 0.0, 1.0);
    head_std[static_cast<std::size_t>(r)] =
        std::sqrt(std::max(0.0, q.row(r).cast<double>().array().square().mean() - mean * mean));
  }
}

DatasetCriticTrainer::DatasetCriticTrainer(DatasetCriticConfig config, const SkillDataset& data,
                                           CriticTrainerOptions options)
    : config_(std::move(config)),
      data_(data),
      options_(std::move(options)),
      pool_(std::make_unique<ThreadPool>(config_.num_threads)) {
  if (config_.num_heads < 1 || config_.batch_size < 1 || config_.eval_every < 1 || config_.checkpoint_every < 1 ||
      config_.warmup_steps < 1) {
    throw ConfigError("", "dataset critic: num_heads, batch_size, eval_every, checkpoint_every and warmup_steps "
                          "must be positive");
  }
  if (!(config_.max_epochs > 0)) throw ConfigError("max_epochs", "must be positive");
  config_.head_architecture().validate();
  split_ = split_by_scene(data_, config_.validation_fraction, kSplitSalt);
  if (split_.train.empty() || split_.validation.empty()) {
    throw InvalidArgumentError("dataset critic: " + std::to_string(split_.train.size()) + " training and " +
                               std::to_string(split_.validation.size()) +
                               " validation samples; both splits need samples");
  }
  const auto seed = static_cast<std::uint64_t>(config_.seed);
  std::vector<Eigen::Index> validation = split_.validation;
  if (static_cast<std::int64_t>(validation.size()) > config_.max_validation_samples) {
    const auto order = permutation(static_cast<Eigen::Index>(validation.size()), derive_seed(seed, kValidationPickStream, 0));
    std::vector<Eigen::Index> kept;
    for (std::int64_t i = 0; i < config_.max_validation_samples; ++i) kept.push_back(validation[order[i]]);
    std::sort(kept.begin(), kept.end());
    validation.swap(kept);
  }
  Rng shuffle(derive_seed(seed, kValidationStream, 0));
  encode_critic_batch(data_, validation, 0, validation.size(), config_.shuffle_other_objects ? &shuffle : nullptr,
                      validation_inputs_, validation_rewards_);
  const MlpArchitecture a = config_.head_architecture();
  for (int h = 0; h < config_.num_heads; ++h) {
    heads_.emplace_back(a);
    Rng init(derive_seed(seed, kInitStream, static_cast<std::uint64_t>(h)));
    heads_.back().initialize_orthogonal(init, config_.init_gain);
    adam_.emplace_back(heads_.back().num_parameters(), AdamOptions{config_.learning_rate});
    ws_.emplace_back();
    ws_.back().reserve(a, config_.batch_size, config_.num_threads);
  }
  best_ = heads_;
  if (config_.time_budget_s <= 0) planned_steps_ = step_cap();
}

DatasetCriticTrainer::~DatasetCriticTrainer() = default;

std::int64_t DatasetCriticTrainer::step_cap() const {
  const auto by_epochs = static_cast<std::int64_t>(std::ceil(config_.max_epochs * double(steps_per_epoch())));
  return config_.max_steps > 0 ? std::min(config_.max_steps, by_epochs) : by_epochs;
}

std::int64_t DatasetCriticTrainer::steps_per_epoch() const {
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(split_.train.size()) / config_.batch_size);
}

std::string DatasetCriticTrainer::checkpoint_path() const {
  return options_.output_directory + "/critic.checkpoint.safetensors";
}
std::string DatasetCriticTrainer::model_stem() const { return options_.output_directory + "/critic"; }

double DatasetCriticTrainer::update() {
  const std::int64_t spe = steps_per_epoch();
  const std::int64_t epoch = step_ / spe;
  if (epoch != epoch_of_order_) {
    const auto order = permutation(static_cast<Eigen::Index>(split_.train.size()),
                                   derive_seed(static_cast<std::uint64_t>(config_.seed), kEpochStream,
                                               static_cast<std::uint64_t>(epoch)));
    epoch_order_.resize(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) epoch_order_[i] = split_.train[static_cast<std::size_t>(order[i])];
    epoch_of_order_ = epoch;
  }
  const auto rows = static_cast<std::size_t>(std::min<std::int64_t>(config_.batch_size, epoch_order_.size()));
  Rng shuffle(derive_seed(static_cast<std::uint64_t>(config_.seed), kShuffleStream, static_cast<std::uint64_t>(step_)));
  encode_critic_batch(data_, epoch_order_, static_cast<std::size_t>((step_ % spe) * config_.batch_size), rows,
                      config_.shuffle_other_objects ? &shuffle : nullptr, batch_inputs_, batch_rewards_);
  const double lr = cosine_learning_rate(config_.learning_rate, config_.final_learning_rate_fraction,
                                         config_.warmup_steps, planned_steps_, step_);
  double loss = 0;
  for (std::size_t h = 0; h < heads_.size(); ++h) {
    heads_[h].forward(batch_inputs_, ws_[h], pool_.get());
    gradient_ = ws_[h].output() - batch_rewards_;
    loss += gradient_.squaredNorm() / double(rows);
    gradient_ *= 2.0f / float(rows);  // ∂ mean_b (Q − r)² / ∂Q
    heads_[h].backward(gradient_, ws_[h], BackwardOptions{true, false}, pool_.get());
    adam_[h].set_learning_rate(lr);
    adam_[h].step(heads_[h].parameters(), heads_[h].gradients());
  }
  return loss / double(heads_.size());
}

CriticEvaluationRecord DatasetCriticTrainer::evaluate() {
  const MatrixF q = head_outputs(heads_, validation_inputs_, pool_.get());
  const Eigen::Index n = q.rows();
  std::vector<double> q_min(static_cast<std::size_t>(n)), outcome(static_cast<std::size_t>(n));
  double loss = 0, spread = 0;
  for (Eigen::Index r = 0; r < n; ++r) {
    const double y = validation_rewards_(r, 0);
    const auto row = q.row(r).cast<double>();
    loss += (row.array() - y).square().mean();
    const double mean = row.mean();
    spread += std::sqrt(std::max(0.0, row.array().square().mean() - mean * mean));
    // A diverged head (non-finite output) must not stop the run here: its loss shows it, the metrics see ½.
    const double lowest = row.minCoeff();
    q_min[static_cast<std::size_t>(r)] = std::isfinite(lowest) ? std::clamp(lowest, 0.0, 1.0) : 0.5;
    outcome[static_cast<std::size_t>(r)] = y;
  }
  const CalibrationMetrics m = calibration_metrics(q_min, outcome, config_.calibration_bins);
  CriticEvaluationRecord rec;
  rec.step = step_;
  rec.epoch = double(step_) / double(steps_per_epoch());
  rec.learning_rate = cosine_learning_rate(config_.learning_rate, config_.final_learning_rate_fraction,
                                           config_.warmup_steps, planned_steps_, std::max<std::int64_t>(step_ - 1, 0));
  rec.train_loss = loss_count_ > 0 ? loss_sum_ / double(loss_count_) : std::numeric_limits<double>::quiet_NaN();
  rec.validation_loss = loss / double(n);
  rec.validation_ece = m.ece;
  rec.validation_auroc = m.auroc;
  rec.validation_brier = m.brier;
  rec.validation_head_std = spread / double(n);
  loss_sum_ = 0;
  loss_count_ = 0;
  if (best_step_ < 0 || rec.validation_loss < best_loss_ - config_.min_improvement) {
    best_loss_ = rec.validation_loss;
    best_step_ = step_;
    evaluations_since_best_ = 0;
    for (std::size_t h = 0; h < heads_.size(); ++h) best_[h].parameters() = heads_[h].parameters();
  } else {
    ++evaluations_since_best_;
  }
  return rec;
}

void DatasetCriticTrainer::write_csv() const {
  std::string text =
      "step,epoch,learning_rate,train_loss,validation_loss,validation_ece,validation_auroc,validation_brier,"
      "validation_head_std,elapsed_s\n";
  char line[512];
  for (const auto& r : history_) {
    std::snprintf(line, sizeof(line), "%lld,%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.1f\n",
                  static_cast<long long>(r.step), r.epoch, r.learning_rate, r.train_loss, r.validation_loss,
                  r.validation_ece, r.validation_auroc, r.validation_brier, r.validation_head_std, r.elapsed_s);
    text += line;
  }
  write_file_atomically(options_.output_directory + "/critic.csv", text);
}

void DatasetCriticTrainer::save_checkpoint() {
  std::vector<TensorView> tensors;
  OJson adam_steps = OJson::array();
  for (std::size_t h = 0; h < heads_.size(); ++h) {
    const std::string p = "head." + std::to_string(h);
    add_network_tensors(tensors, p, heads_[h], &adam_[h]);
    add_network_tensors(tensors, "best." + std::to_string(h), best_[h], nullptr);
    adam_steps.push_back(adam_[h].steps());
  }
  OJson history = OJson::array();
  for (const auto& r : history_) history.push_back(to_json(r));
  const OJson state = {{"step", step_},
                       {"planned_steps", planned_steps_},
                       {"best_step", best_step_},
                       {"best_loss", best_loss_},
                       {"evaluations_since_best", evaluations_since_best_},
                       {"loss_sum", loss_sum_},
                       {"loss_count", loss_count_},
                       {"elapsed_s", elapsed_s_},
                       {"eval_seconds", eval_seconds_},
                       {"stop_reason", stop_reason_},
                       {"adam_steps", adam_steps},
                       {"history", history}};
  write_safetensors(checkpoint_path(), tensors,
                    {{"format", kCheckpointFormat},
                     {"config", config_to_json(config_).dump()},
                     {"identity", data_identity(data_).dump()},
                     {"state", state.dump()},
                     {"git_revision", build_git_revision()}});
}

bool DatasetCriticTrainer::resume() {
  const std::string path = checkpoint_path();
  if (!std::filesystem::exists(path)) return false;
  const SafetensorsFile file = SafetensorsFile::read(path);
  if (file.metadata().count("format") == 0 || file.metadata("format") != kCheckpointFormat) {
    throw FileFormatError(path + ": not a dataset critic checkpoint");
  }
  try {
    std::vector<std::string> diffs = config_differences(OJson::parse(file.metadata("config")),
                                                        config_to_json(config_), kResumableKeys);
    const OJson identity = OJson::parse(file.metadata("identity"));
    if (identity != data_identity(data_)) {
      diffs.push_back("the data differ: " + identity.dump() + " there, " + data_identity(data_).dump() + " now");
    }
    refuse_resumption(path, diffs);
    const OJson state = OJson::parse(file.metadata("state"));
    for (std::size_t h = 0; h < heads_.size(); ++h) {
      restore_network_tensors(file, "head." + std::to_string(h), heads_[h], &adam_[h],
                              state.at("adam_steps").at(h).get<std::int64_t>());
      restore_network_tensors(file, "best." + std::to_string(h), best_[h], nullptr, 0);
    }
    step_ = state.at("step").get<std::int64_t>();
    planned_steps_ = state.at("planned_steps").get<std::int64_t>();
    best_step_ = state.at("best_step").get<std::int64_t>();
    best_loss_ = number(state, "best_loss");
    evaluations_since_best_ = state.at("evaluations_since_best").get<int>();
    loss_sum_ = number(state, "loss_sum");
    loss_count_ = state.at("loss_count").get<std::int64_t>();
    elapsed_s_ = number(state, "elapsed_s");
    eval_seconds_ = number(state, "eval_seconds");
    stop_reason_ = state.at("stop_reason").get<std::string>();
    history_.clear();
    for (const OJson& r : state.at("history")) history_.push_back(record_from_json(r));
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(path + ": " + e.what());
  }
  epoch_of_order_ = -1;
  write_csv();
  return true;
}

void DatasetCriticTrainer::finish(const std::string& reason) {
  if (history_.empty() || history_.back().step != step_) {
    history_.push_back(evaluate());
    history_.back().elapsed_s = elapsed_s_;
  }
  stop_reason_ = reason;
  save_checkpoint();
  write_csv();
  if (options_.after_evaluation) options_.after_evaluation(history_);
  const CriticEvaluationRecord* best = nullptr;
  for (const auto& r : history_) {
    if (r.step == best_step_) best = &r;
  }
  OJson training = config_to_json(config_);
  training["pipeline"] = "dataset";
  training["steps"] = step_;
  training["planned_steps"] = planned_steps_;
  training["epochs"] = double(step_) / double(steps_per_epoch());
  training["stop_reason"] = stop_reason_;
  training["best_step"] = best_step_;
  training["elapsed_s"] = elapsed_s_;
  training["data"] = data_identity(data_);
  training["data"]["shards"] = data_.shards;
  training["train_samples"] = split_.train.size();
  training["validation_samples"] = split_.validation.size();
  training["validation_samples_evaluated"] = validation_rewards_.rows();
  training["split"] = "scene seeds hashed with salt " + std::to_string(kSplitSalt);
  training["deviations"] = OJson::array(
      {"wall-clock budget turned into a step count after warm-up, instead of 3M steps (5M for place)",
       "epochs over a shuffled train split instead of uniform sampling with replacement",
       "batch " + std::to_string(config_.batch_size) + " and learning rate " + std::to_string(config_.learning_rate) +
           " instead of 128 and 1e-4",
       "linear learning-rate warm-up before the cosine decay",
       "early stopping on the validation loss; the best validation model is kept instead of the final one",
       "MSE for every primitive (the reference uses BCE with a sigmoid for pick): the rollout engine, SCOD and "
       "the skill library consume identity-output critics",
       "validation split by a hash of the scene seed instead of 4 separate validation shards"});
  for (const auto& [key, value] : options_.training_notes.items()) training[key] = value;
  OJson metrics = OJson::object();
  if (best) metrics["validation"] = to_json(*best);
  save_dataset_critic(model_stem(), best_, data_.environment, training, metrics);
}

void DatasetCriticTrainer::train(std::int64_t stop_at_step) {
  std::filesystem::create_directories(options_.output_directory);
  if (finished()) {
    finish(stop_reason_);  // rewrites the model (e.g. deleted since)
    return;
  }
  const auto session_start = Clock::now();
  const double elapsed_before = elapsed_s_;
  double eval_in_session = 0;
  const std::int64_t session_first_step = step_;
  auto now_elapsed = [&] { return elapsed_before + std::chrono::duration<double>(Clock::now() - session_start).count(); };
  auto run_evaluation = [&] {
    const auto t0 = Clock::now();
    history_.push_back(evaluate());
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    eval_in_session += seconds;
    eval_seconds_ = seconds;
    elapsed_s_ = now_elapsed();
    history_.back().elapsed_s = elapsed_s_;
    write_csv();
    if (options_.after_evaluation) options_.after_evaluation(history_);
  };
  if (history_.empty()) run_evaluation();  // the untrained heads: the curves' first point and the eval cost
  const std::int64_t cap = step_cap();
  while (true) {
    if (planned_steps_ > 0 && step_ >= planned_steps_) {
      finish("planned steps reached");
      return;
    }
    if (stop_at_step >= 0 && step_ >= stop_at_step) return;
    loss_sum_ += update();
    ++loss_count_;
    ++step_;
    if (planned_steps_ == 0 && step_ >= config_.warmup_steps) {
      const double seconds = now_elapsed() - elapsed_before - eval_in_session;
      const double per_step = seconds / double(std::max<std::int64_t>(step_ - session_first_step, 1));
      planned_steps_ = plan_steps(config_.time_budget_s, now_elapsed(), step_, per_step, eval_seconds_,
                                  config_.eval_every, cap);
    }
    elapsed_s_ = now_elapsed();
    if (step_ % config_.eval_every == 0 || step_ == planned_steps_) {
      run_evaluation();
      if (config_.patience > 0 && evaluations_since_best_ >= config_.patience) {
        finish("early stopping: no validation improvement in " + std::to_string(config_.patience) + " evaluations");
        return;
      }
    }
    if (config_.time_budget_s > 0 && elapsed_s_ > 1.25 * config_.time_budget_s) {
      finish("wall-clock budget exceeded by 25 %");
      return;
    }
    if (step_ % config_.checkpoint_every == 0) save_checkpoint();
    if (options_.on_progress && (step_ % 100 == 0 || step_ == planned_steps_)) {
      CriticTrainingProgress p;
      p.step = step_;
      p.planned_steps = planned_steps_;
      const double session = now_elapsed() - elapsed_before;
      p.steps_per_second = session > 0 ? double(step_ - session_first_step) / session : 0;
      p.train_loss = loss_count_ > 0 ? loss_sum_ / double(loss_count_) : 0;
      p.last = history_.empty() ? nullptr : &history_.back();
      options_.on_progress(p);
    }
    if (options_.after_step) options_.after_step(step_);
  }
}

void save_dataset_critic(const std::string& stem, const std::vector<MlpF>& heads, const SkillEnvironmentInfo& info,
                         const nlohmann::ordered_json& training, const nlohmann::ordered_json& metrics) {
  ModelManifest m = skill_manifest(kDatasetCriticKind, info);
  m.settings["heads"] = heads.size();
  m.settings["critic_aggregation"] = "min";
  m.settings["critic_clip"] = OJson::array({0.0, 1.0});
  m.settings["loss"] = "mse";
  m.settings["uncertainty"] = "population std of the raw head outputs";
  m.training = training;
  m.metrics = metrics;
  std::vector<std::pair<std::string, const MlpF*>> networks;
  for (std::size_t h = 0; h < heads.size(); ++h) networks.push_back({"critic." + std::to_string(h), &heads[h]});
  save_model(stem, m, networks);
}

std::vector<MlpF> load_dataset_critic(const std::string& stem, const SkillEnvironmentInfo& info,
                                      ModelManifest* manifest) {
  const LoadedModel model = load_model(stem, skill_expectations(kDatasetCriticKind, info));
  std::vector<MlpF> heads;
  for (std::size_t h = 0;; ++h) {
    const NamedArchitecture* n = model.manifest.find_network("critic." + std::to_string(h));
    if (!n) break;
    const MlpArchitecture& a = n->architecture;
    if (a.input_size != kStateDimension + kActionDimension || a.output_size != 1 ||
        a.output_activation != Activation::kIdentity) {
      throw ModelMismatchError("model " + stem + ": network critic." + std::to_string(h) + " is " + a.to_string() +
                               ", a critic head must be 100-…-1 with an identity output");
    }
    heads.push_back(model.network("critic." + std::to_string(h)));
  }
  if (heads.empty()) throw FileFormatError(model_paths(stem).manifest + ": no critic.0 network");
  if (manifest) *manifest = model.manifest;
  return heads;
}

}  // namespace stap::nn
