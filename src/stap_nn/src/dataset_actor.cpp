#include "stap_nn/dataset_actor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "stap_core/errors.hpp"
#include "stap_nn/build_info.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/json_config.hpp"
#include "stap_nn/network_checkpoint.hpp"
#include "stap_nn/safetensors.hpp"
#include "stap_nn/training_budget.hpp"

namespace stap::nn {

namespace {

using OJson = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

constexpr const char* kCheckpointFormat = "stap.dataset_actor_checkpoint";
constexpr std::uint64_t kInitStream = 41, kBatchStream = 42, kValidationStream = 43, kValidationPickStream = 44;
const std::set<std::string> kResumableKeys = {"time_budget_s", "max_steps", "checkpoint_every", "num_threads"};

OJson to_json(const ActorEvaluationRecord& r) {
  return {{"step", r.step},         {"actor_loss", r.actor_loss}, {"entropy", r.entropy},
          {"temperature", r.temperature}, {"train_q", r.train_q},    {"validation_q", r.validation_q},
          {"elapsed_s", r.elapsed_s}};
}

ActorEvaluationRecord record_from_json(const OJson& j) {
  ActorEvaluationRecord r;
  r.step = j.at("step").get<std::int64_t>();
  r.actor_loss = j.at("actor_loss").get<double>();
  r.entropy = j.at("entropy").get<double>();
  r.temperature = j.at("temperature").get<double>();
  r.train_q = j.at("train_q").get<double>();
  r.validation_q = j.at("validation_q").get<double>();
  r.elapsed_s = j.at("elapsed_s").get<double>();
  return r;
}

OJson data_identity(const SkillDataset& d, const std::vector<MlpF>& heads) {
  OJson critic = OJson::array();
  for (const MlpF& h : heads) {
    critic.push_back(fnv1a64_hex(h.parameters().data(), sizeof(float) * static_cast<std::size_t>(h.num_parameters())));
  }
  return {{"samples", d.size()},
          {"skill", d.environment.skill},
          {"states_fnv1a64", fnv1a64_hex(d.states.data(), sizeof(float) * static_cast<std::size_t>(d.states.size()))},
          {"critic_fnv1a64", critic}};
}

}  // namespace

SacConfig DatasetActorTrainer::sac_config() const {
  SacConfig c;
  c.actor_hidden_sizes = config_.hidden_sizes;
  c.log_std_min = config_.log_std_min;
  c.log_std_max = config_.log_std_max;
  c.init_gain = config_.init_gain;
  c.actor_learning_rate = config_.learning_rate;
  c.temperature_learning_rate = config_.temperature_learning_rate;
  c.initial_temperature = config_.initial_temperature;
  c.target_entropy = config_.target_entropy;
  c.batch_size = config_.batch_size;
  c.seed = config_.seed;
  c.num_threads = config_.num_threads;
  c.shuffle_other_objects = config_.shuffle_other_objects;
  c.critic_learning_rate = 0;  // frozen
  return c;
}

DatasetActorTrainer::DatasetActorTrainer(DatasetActorConfig config, const SkillDataset& data,
                                         const std::vector<MlpF>& critic_heads, ActorTrainerOptions options)
    : config_(std::move(config)), data_(data), options_(std::move(options)) {
  if (critic_heads.empty()) throw InvalidArgumentError("dataset actor: no critic heads");
  if (config_.batch_size < 1 || config_.eval_every < 1 || config_.checkpoint_every < 1) {
    throw ConfigError("", "dataset actor: batch_size, eval_every and checkpoint_every must be positive");
  }
  if (config_.time_budget_s <= 0 && config_.max_steps <= 0) {
    throw ConfigError("max_steps", "needs a value when there is no time budget");
  }
  SacConfig sac = sac_config();
  sac.num_critics = static_cast<int>(critic_heads.size());
  sac.critic_hidden_sizes = critic_heads[0].architecture().hidden_sizes;
  agent_ = std::make_unique<SacAgent>(sac, derive_seed(static_cast<std::uint64_t>(config_.seed), kInitStream, 0));
  for (std::size_t h = 0; h < critic_heads.size(); ++h) {
    if (critic_heads[h].architecture() != agent_->critic(static_cast<int>(h)).architecture()) {
      throw InvalidArgumentError("dataset actor: critic head " + std::to_string(h) + " is " +
                                 critic_heads[h].architecture().to_string() + ", expected " +
                                 agent_->critic(static_cast<int>(h)).architecture().to_string());
    }
    agent_->critic(static_cast<int>(h)).parameters() = critic_heads[h].parameters();
  }
  split_ = split_by_scene(data_, 0.2, kSplitSalt);
  if (split_.train.empty() || split_.validation.empty()) {
    throw InvalidArgumentError("dataset actor: " + std::to_string(split_.train.size()) + " training and " +
                               std::to_string(split_.validation.size()) + " validation samples");
  }
  std::vector<Eigen::Index> validation = split_.validation;
  if (static_cast<std::int64_t>(validation.size()) > config_.max_validation_samples) {
    const auto order = permutation(static_cast<Eigen::Index>(validation.size()),
                                   derive_seed(static_cast<std::uint64_t>(config_.seed), kValidationPickStream, 0));
    std::vector<Eigen::Index> kept;
    for (std::int64_t i = 0; i < config_.max_validation_samples; ++i) kept.push_back(validation[order[i]]);
    std::sort(kept.begin(), kept.end());
    validation.swap(kept);
  }
  Rng shuffle(derive_seed(static_cast<std::uint64_t>(config_.seed), kValidationStream, 0));
  encode_policy_batch(data_, validation, 0, validation.size(), config_.shuffle_other_objects ? &shuffle : nullptr,
                      validation_states_);
  if (config_.time_budget_s <= 0) planned_steps_ = config_.max_steps;
}

DatasetActorTrainer::~DatasetActorTrainer() = default;

std::string DatasetActorTrainer::checkpoint_path() const {
  return options_.output_directory + "/actor.checkpoint.safetensors";
}
std::string DatasetActorTrainer::model_stem() const { return options_.output_directory + "/sac"; }

void DatasetActorTrainer::update() {
  Rng rng(derive_seed(static_cast<std::uint64_t>(config_.seed), kBatchStream, static_cast<std::uint64_t>(step_)));
  const auto b = static_cast<std::size_t>(config_.batch_size);
  std::vector<Eigen::Index> rows(b);
  for (std::size_t i = 0; i < b; ++i) rows[i] = split_.train[uniform_index(rng, split_.train.size())];
  encode_policy_batch(data_, rows, 0, b, config_.shuffle_other_objects ? &rng : nullptr, batch_states_);
  noise_.resize(static_cast<Eigen::Index>(b), kActionDimension);
  for (Eigen::Index i = 0; i < noise_.size(); ++i) noise_.data()[i] = static_cast<float>(standard_normal(rng));
  SacAgent& agent = *agent_;
  const double alpha = agent.temperature();
  const SacAgent::ActorLoss loss = agent.actor_loss(batch_states_, noise_, true);
  agent.actor_optimizer().step(agent.actor().parameters(), agent.actor().gradients());
  VectorF log_alpha = VectorF::Constant(1, agent.log_temperature());
  const VectorF gradient = VectorF::Constant(1, loss.log_temperature_gradient);
  agent.temperature_optimizer().step(log_alpha, gradient);
  agent.set_log_temperature(log_alpha[0]);
  sums_[0] += loss.loss;
  sums_[1] += -loss.mean_log_prob;
  sums_[2] += alpha;
  sums_[3] += loss.mean_q;
  ++count_;
}

double DatasetActorTrainer::validation_q() {
  agent_->act(validation_states_, true, nullptr, actions_);
  agent_->q_values(validation_states_, actions_, q_);
  return q_.cast<double>().mean();
}

void DatasetActorTrainer::evaluate_row() {
  const auto t0 = Clock::now();
  ActorEvaluationRecord r;
  r.step = step_;
  const double n = count_ > 0 ? double(count_) : 1.0;
  r.actor_loss = sums_[0] / n;
  r.entropy = sums_[1] / n;
  r.temperature = count_ > 0 ? sums_[2] / n : agent_->temperature();
  r.train_q = sums_[3] / n;
  r.validation_q = validation_q();
  std::fill(std::begin(sums_), std::end(sums_), 0.0);
  count_ = 0;
  eval_seconds_ = std::chrono::duration<double>(Clock::now() - t0).count();
  r.elapsed_s = elapsed_s_;
  history_.push_back(r);
  write_csv();
  if (options_.after_evaluation) options_.after_evaluation(history_);
}

void DatasetActorTrainer::write_csv() const {
  std::string text = "step,actor_loss,entropy,temperature,train_q,validation_q,elapsed_s\n";
  char line[256];
  for (const auto& r : history_) {
    std::snprintf(line, sizeof(line), "%lld,%.6g,%.6g,%.6g,%.6g,%.6g,%.1f\n", static_cast<long long>(r.step),
                  r.actor_loss, r.entropy, r.temperature, r.train_q, r.validation_q, r.elapsed_s);
    text += line;
  }
  write_file_atomically(options_.output_directory + "/actor.csv", text);
}

void DatasetActorTrainer::save_checkpoint() {
  SacAgent& a = *agent_;
  std::vector<TensorView> tensors;
  add_network_tensors(tensors, "actor", a.actor(), &a.actor_optimizer());
  tensors.push_back({"temperature.adam.m", DType::kF32, {1}, a.temperature_optimizer().first_moment().data()});
  tensors.push_back({"temperature.adam.v", DType::kF32, {1}, a.temperature_optimizer().second_moment().data()});
  OJson history = OJson::array();
  for (const auto& r : history_) history.push_back(to_json(r));
  const OJson state = {{"step", step_},
                       {"planned_steps", planned_steps_},
                       {"log_temperature", static_cast<double>(a.log_temperature())},
                       {"actor_adam_steps", a.actor_optimizer().steps()},
                       {"temperature_adam_steps", a.temperature_optimizer().steps()},
                       {"sums", OJson::array({sums_[0], sums_[1], sums_[2], sums_[3]})},
                       {"count", count_},
                       {"elapsed_s", elapsed_s_},
                       {"eval_seconds", eval_seconds_},
                       {"finished", finished_},
                       {"history", history}};
  std::vector<MlpF> heads;
  for (int h = 0; h < a.num_critics(); ++h) heads.push_back(a.critic(h));
  write_safetensors(checkpoint_path(), tensors,
                    {{"format", kCheckpointFormat},
                     {"config", config_to_json(config_).dump()},
                     {"identity", data_identity(data_, heads).dump()},
                     {"state", state.dump()},
                     {"git_revision", build_git_revision()}});
}

bool DatasetActorTrainer::resume() {
  const std::string path = checkpoint_path();
  if (!std::filesystem::exists(path)) return false;
  const SafetensorsFile file = SafetensorsFile::read(path);
  if (file.metadata().count("format") == 0 || file.metadata("format") != kCheckpointFormat) {
    throw FileFormatError(path + ": not a dataset actor checkpoint");
  }
  SacAgent& a = *agent_;
  try {
    std::vector<std::string> diffs =
        config_differences(OJson::parse(file.metadata("config")), config_to_json(config_), kResumableKeys);
    std::vector<MlpF> heads;
    for (int h = 0; h < a.num_critics(); ++h) heads.push_back(a.critic(h));
    const OJson identity = OJson::parse(file.metadata("identity")), now = data_identity(data_, heads);
    if (identity != now) diffs.push_back("the data or the critic differ: " + identity.dump() + " there, " + now.dump() + " now");
    refuse_resumption(path, diffs);
    const OJson state = OJson::parse(file.metadata("state"));
    restore_network_tensors(file, "actor", a.actor(), &a.actor_optimizer(), state.at("actor_adam_steps").get<std::int64_t>());
    VectorF m(1), v(1);
    file.copy_to("temperature.adam.m", DType::kF32, {1}, m.data());
    file.copy_to("temperature.adam.v", DType::kF32, {1}, v.data());
    a.temperature_optimizer().set_state(state.at("temperature_adam_steps").get<std::int64_t>(), m, v);
    a.set_log_temperature(static_cast<float>(state.at("log_temperature").get<double>()));
    step_ = state.at("step").get<std::int64_t>();
    planned_steps_ = state.at("planned_steps").get<std::int64_t>();
    for (int i = 0; i < 4; ++i) sums_[i] = state.at("sums").at(i).get<double>();
    count_ = state.at("count").get<std::int64_t>();
    elapsed_s_ = state.at("elapsed_s").get<double>();
    eval_seconds_ = state.at("eval_seconds").get<double>();
    finished_ = state.at("finished").get<bool>();
    history_.clear();
    for (const OJson& r : state.at("history")) history_.push_back(record_from_json(r));
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(path + ": " + e.what());
  }
  write_csv();
  return true;
}

void DatasetActorTrainer::finish() {
  if (history_.empty() || history_.back().step != step_) evaluate_row();
  finished_ = true;
  save_checkpoint();
  OJson training = config_to_json(config_);
  training["pipeline"] = "dataset";
  training["steps"] = step_;
  training["planned_steps"] = planned_steps_;
  training["elapsed_s"] = elapsed_s_;
  training["critic"] = "frozen dataset critic, min over " + std::to_string(agent_->num_critics()) + " heads";
  training["data"] = {{"samples", data_.size()}, {"shards", data_.shards}, {"train_samples", split_.train.size()}};
  training["deviations"] = OJson::array(
      {"wall-clock budget planned into a step count after warm-up, capped at the reference's 250k steps"});
  for (const auto& [key, value] : options_.training_notes.items()) training[key] = value;
  OJson metrics = {{"validation_q_deterministic", history_.back().validation_q},
                   {"entropy", history_.back().entropy},
                   {"temperature", static_cast<double>(agent_->temperature())}};
  save_sac_model(model_stem(), *agent_, data_.environment, training, metrics);
}

void DatasetActorTrainer::train(std::int64_t stop_at_step) {
  std::filesystem::create_directories(options_.output_directory);
  if (finished_) {
    finish();
    return;
  }
  const auto start = Clock::now();
  const double before = elapsed_s_;
  const std::int64_t first = step_;
  double eval_time = 0;
  auto elapsed = [&] { return before + std::chrono::duration<double>(Clock::now() - start).count(); };
  if (history_.empty()) {
    evaluate_row();
    eval_time += eval_seconds_;
  }
  while (true) {
    if (planned_steps_ > 0 && step_ >= planned_steps_) {
      elapsed_s_ = elapsed();
      finish();
      return;
    }
    if (stop_at_step >= 0 && step_ >= stop_at_step) return;
    update();
    ++step_;
    elapsed_s_ = elapsed();
    if (planned_steps_ == 0 && step_ >= config_.plan_after_steps) {
      const double per_step = (elapsed_s_ - before - eval_time) / double(std::max<std::int64_t>(step_ - first, 1));
      planned_steps_ = plan_steps(config_.time_budget_s, elapsed_s_, step_, per_step, eval_seconds_,
                                  config_.eval_every, config_.max_steps);
    }
    if (step_ % config_.eval_every == 0 && step_ != planned_steps_) {
      evaluate_row();
      eval_time += eval_seconds_;
    }
    if (config_.time_budget_s > 0 && elapsed_s_ > 1.25 * config_.time_budget_s) planned_steps_ = step_;
    if (step_ % config_.checkpoint_every == 0) save_checkpoint();
    if (options_.on_progress && (step_ % 100 == 0 || step_ == planned_steps_)) {
      const double session = elapsed_s_ - before;
      options_.on_progress(step_, planned_steps_, session > 0 ? double(step_ - first) / session : 0);
    }
    if (options_.after_step) options_.after_step(step_);
  }
}

}  // namespace stap::nn
