#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "stap_core/errors.hpp"
#include "stap_nn/build_info.hpp"
#include "stap_nn/json_config.hpp"
#include "stap_nn/sac.hpp"

namespace stap::nn {

namespace {

// Independent random streams of a run, all derived from config.seed.
constexpr std::uint64_t kEpisodeStream = 1;  // episode e of warm-up and training: reset(derive_seed(seed, 1, e))
constexpr std::uint64_t kEvalStream = 2;     // evaluation episode j
constexpr std::uint64_t kInitStream = 3;     // network initialisation
constexpr std::uint64_t kSampleStream = 4;   // replay sampling, shuffles, actor noise, exploration

constexpr const char* kCheckpointFormat = "stap.sac_checkpoint";
constexpr int kCheckpointVersion = 1;

// Config keys that may change between a checkpoint and its resumption: they do not change the numbers.
const std::set<std::string> kResumableKeys = {"train_steps", "checkpoint_every", "log_every", "num_threads"};

using Clock = std::chrono::steady_clock;

Json info_to_json(const SkillEnvironmentInfo& info) {
  Json j = Json::object();
  j["skill"] = info.skill;
  j["state_layout"] = info.state_layout;
  j["normalization"] = to_json(info.normalization);
  j["simulator_preset"] = info.simulator_preset;
  return j;
}

Json to_json(const TrainingRecord& r) {
  Json j = Json::object();
  j["step"] = static_cast<std::int64_t>(r.step);
  j["episodes"] = static_cast<std::int64_t>(r.episodes);
  j["critic_loss"] = r.critic_loss;
  j["actor_loss"] = r.actor_loss;
  j["temperature"] = r.temperature;
  j["entropy"] = r.entropy;
  j["q_mean"] = r.q_mean;
  j["collect_success_rate"] = r.collect_success_rate;
  return j;
}

TrainingRecord training_record_from_json(const Json& j) {
  TrainingRecord r;
  r.step = json_int(j.at("step"));
  r.episodes = json_int(j.at("episodes"));
  r.critic_loss = json_double(j.at("critic_loss"));
  r.actor_loss = json_double(j.at("actor_loss"));
  r.temperature = json_double(j.at("temperature"));
  r.entropy = json_double(j.at("entropy"));
  r.q_mean = json_double(j.at("q_mean"));
  r.collect_success_rate = json_double(j.at("collect_success_rate"));
  return r;
}

Json to_json(const EvaluationRecord& r) {
  Json j = Json::object();
  j["step"] = static_cast<std::int64_t>(r.step);
  j["episodes"] = r.episodes;
  j["success_rate"] = r.success_rate;
  j["mean_q"] = r.mean_q;
  j["calibration_error"] = r.calibration_error;
  j["brier"] = r.brier;
  return j;
}

EvaluationRecord evaluation_record_from_json(const Json& j) {
  EvaluationRecord r;
  r.step = json_int(j.at("step"));
  r.episodes = static_cast<int>(json_int(j.at("episodes")));
  r.success_rate = json_double(j.at("success_rate"));
  r.mean_q = json_double(j.at("mean_q"));
  r.calibration_error = json_double(j.at("calibration_error"));
  r.brier = json_double(j.at("brier"));
  return r;
}

std::string format_row(std::initializer_list<double> values) {
  std::string line;
  char buf[64];
  for (double v : values) {
    std::snprintf(buf, sizeof(buf), "%.9g", v);
    if (!line.empty()) line += ",";
    line += buf;
  }
  return line + "\n";
}

std::string training_row(const TrainingRecord& r) {
  return format_row({double(r.step), double(r.episodes), r.critic_loss, r.actor_loss, r.temperature, r.entropy,
                     r.q_mean, r.collect_success_rate});
}

std::string evaluation_row(const EvaluationRecord& r) {
  return format_row({double(r.step), double(r.episodes), r.success_rate, r.mean_q, r.calibration_error, r.brier});
}

const char* kTrainHeader = "step,episodes,critic_loss,actor_loss,temperature,entropy,q_mean,collect_success_rate\n";
const char* kEvalHeader = "step,episodes,success_rate,mean_q,calibration_error,brier\n";

}  // namespace

bool TrainingRecord::operator==(const TrainingRecord& o) const {
  return step == o.step && episodes == o.episodes && critic_loss == o.critic_loss && actor_loss == o.actor_loss &&
         temperature == o.temperature && entropy == o.entropy && q_mean == o.q_mean &&
         collect_success_rate == o.collect_success_rate;
}

bool EvaluationRecord::operator==(const EvaluationRecord& o) const {
  return step == o.step && episodes == o.episodes && success_rate == o.success_rate && mean_q == o.mean_q &&
         calibration_error == o.calibration_error && brier == o.brier;
}

SacTrainer::SacTrainer(SacConfig config, SkillEnvironment& environment, SacTrainerOptions options)
    : config_(std::move(config)),
      environment_(environment),
      info_(environment.info()),
      options_(std::move(options)),
      replay_(static_cast<std::size_t>(std::max<std::int64_t>(config_.replay_capacity, 1))),
      rng_(derive_seed(static_cast<std::uint64_t>(config_.seed), kSampleStream, 0)) {
  config_.validate();
  if (options_.output_directory.empty()) throw ConfigError("output_directory", "must be set");
  std::error_code ec;
  std::filesystem::create_directories(options_.output_directory, ec);
  if (ec) throw FileFormatError("cannot create " + options_.output_directory + ": " + ec.message());
  agent_ = std::make_unique<SacAgent>(config_, derive_seed(static_cast<std::uint64_t>(config_.seed), kInitStream, 0));
}

SacTrainer::~SacTrainer() = default;

std::string SacTrainer::checkpoint_path() const { return options_.output_directory + "/checkpoint.safetensors"; }
std::string SacTrainer::model_stem() const { return options_.output_directory + "/model"; }

void SacTrainer::report(const std::string& phase, double rate, std::int64_t total, std::int64_t done) {
  if (!options_.on_progress) return;
  TrainingProgress p;
  p.phase = phase;
  p.step = step_;
  p.total_steps = config_.train_steps;
  p.episodes = episodes_;
  p.steps_per_second = rate;
  p.eta_seconds = rate > 0 ? double(total - done) / rate : 0.0;
  p.last_record = training_log_.empty() ? nullptr : &training_log_.back();
  p.last_evaluation = evaluations_.empty() ? nullptr : &evaluations_.back();
  options_.on_progress(p);
}

void SacTrainer::append_csv(const std::string& file, const std::string& line) {
  const std::string path = options_.output_directory + "/" + file;
  const bool fresh = !std::filesystem::exists(path);
  std::ofstream out(path, std::ios::app);
  if (!out) throw FileFormatError("cannot write " + path);
  if (fresh) out << (file == "train.csv" ? kTrainHeader : kEvalHeader);
  out << line;
}

void SacTrainer::rewrite_csvs() {
  std::string train = kTrainHeader, eval = kEvalHeader;
  for (const auto& r : training_log_) train += training_row(r);
  for (const auto& r : evaluations_) eval += evaluation_row(r);
  write_file_atomically(options_.output_directory + "/train.csv", train);
  write_file_atomically(options_.output_directory + "/eval.csv", eval);
}

void SacTrainer::run_warmup() {
  const auto start = Clock::now();
  const std::int64_t first = episodes_;
  while (episodes_ < config_.warmup_episodes) {
    const SkillObservation obs =
        environment_.reset(derive_seed(static_cast<std::uint64_t>(config_.seed), kEpisodeStream,
                                       static_cast<std::uint64_t>(episodes_)));
    const ActionVector action = environment_.sample_heuristic_action();
    const SkillStepResult result = environment_.step(action);
    replay_.add({obs.dynamics_state, action, result.reward, result.next_dynamics_state, obs.num_object_rows,
                 obs.num_argument_rows});
    ++episodes_;
    if (episodes_ % config_.log_every == 0) {
      const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
      report("warmup", seconds > 0 ? double(episodes_ - first) / seconds : 0, config_.warmup_episodes, episodes_);
    }
  }
  warmup_done_ = true;
  save_checkpoint();
  report("warmup", 0, config_.warmup_episodes, episodes_);
}

void SacTrainer::run_step() {
  const SkillObservation obs = environment_.reset(
      derive_seed(static_cast<std::uint64_t>(config_.seed), kEpisodeStream, static_cast<std::uint64_t>(episodes_)));
  const ActionVector action = agent_->act(obs.policy_state, false, &rng_);
  const SkillStepResult result = environment_.step(action);
  replay_.add({obs.dynamics_state, action, result.reward, result.next_dynamics_state, obs.num_object_rows,
               obs.num_argument_rows});
  ++episodes_;
  accumulator_.successes += result.reward;
  accumulator_.collected += 1;

  replay_.sample(config_.batch_size, rng_, config_.shuffle_other_objects, batch_);
  const SacUpdateMetrics m = agent_->update(batch_, rng_);
  accumulator_.critic_loss += m.critic_loss;
  accumulator_.actor_loss += m.actor_loss;
  accumulator_.temperature += m.temperature;
  accumulator_.entropy += m.entropy;
  accumulator_.q_mean += m.q_mean;
  accumulator_.updates += 1;
  ++step_;
}

void SacTrainer::record_training_row() {
  if (accumulator_.updates == 0) return;
  const double n = static_cast<double>(accumulator_.updates);
  TrainingRecord r;
  r.step = step_;
  r.episodes = episodes_;
  r.critic_loss = accumulator_.critic_loss / n;
  r.actor_loss = accumulator_.actor_loss / n;
  r.temperature = accumulator_.temperature / n;
  r.entropy = accumulator_.entropy / n;
  r.q_mean = accumulator_.q_mean / n;
  r.collect_success_rate = accumulator_.collected > 0 ? accumulator_.successes / double(accumulator_.collected) : 0;
  accumulator_ = Accumulator{};
  training_log_.push_back(r);
  append_csv("train.csv", training_row(r));
}

EvaluationRecord SacTrainer::evaluate(int episodes) {
  EvaluationRecord r;
  r.step = step_;
  r.episodes = episodes;
  if (episodes <= 0) return r;
  double successes = 0, q_sum = 0, brier = 0;
  MatrixF state(1, kStateDimension), action, q;
  for (int j = 0; j < episodes; ++j) {
    const SkillObservation obs = environment_.reset(
        derive_seed(static_cast<std::uint64_t>(config_.seed), kEvalStream, static_cast<std::uint64_t>(j)));
    state.row(0) = obs.policy_state;
    agent_->act(state, true, nullptr, action);
    agent_->q_values(state, action, q);
    const SkillStepResult result = environment_.step(action.row(0));
    successes += result.reward;
    q_sum += q(0, 0);
    brier += (q(0, 0) - result.reward) * (q(0, 0) - result.reward);
  }
  r.success_rate = successes / episodes;
  r.mean_q = q_sum / episodes;
  r.calibration_error = std::fabs(r.mean_q - r.success_rate);
  r.brier = brier / episodes;
  return r;
}

void SacTrainer::train(std::int64_t stop_at_step) {
  if (!warmup_done_) {
    rewrite_csvs();  // a fresh run: start the logs afresh
    run_warmup();
  }
  const auto start = Clock::now();
  const std::int64_t first = step_;
  const std::int64_t end = stop_at_step >= 0 ? std::min(stop_at_step, config_.train_steps) : config_.train_steps;
  while (step_ < end) {
    run_step();
    if (step_ % config_.log_every == 0) {
      record_training_row();
      const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
      report("train", seconds > 0 ? double(step_ - first) / seconds : 0, config_.train_steps, step_);
    }
    if (config_.eval_every > 0 && step_ % config_.eval_every == 0 && config_.eval_episodes > 0) {
      evaluations_.push_back(evaluate(config_.eval_episodes));
      append_csv("eval.csv", evaluation_row(evaluations_.back()));
    }
    if (config_.checkpoint_every > 0 && step_ % config_.checkpoint_every == 0 && step_ < config_.train_steps) {
      save_checkpoint();
    }
    if (options_.after_step) options_.after_step(step_);
  }
  if (step_ >= config_.train_steps) finish();
}

void SacTrainer::finish() {
  if (config_.eval_episodes > 0 && (evaluations_.empty() || evaluations_.back().step != step_)) {
    evaluations_.push_back(evaluate(config_.eval_episodes));
    append_csv("eval.csv", evaluation_row(evaluations_.back()));
  }
  record_training_row();
  save_checkpoint();
  Json training = Json::object();
  training["config"] = config_to_json(config_);
  training["seed"] = static_cast<std::int64_t>(config_.seed);
  training["steps"] = static_cast<std::int64_t>(step_);
  training["episodes"] = static_cast<std::int64_t>(episodes_);
  for (const auto& [key, value] : json_object(options_.training_notes).items()) training[key] = value;
  Json metrics = Json::object();
  if (!evaluations_.empty()) metrics["evaluation"] = to_json(evaluations_.back());
  if (!training_log_.empty()) metrics["training"] = to_json(training_log_.back());
  if (options_.final_metrics) metrics["test"] = options_.final_metrics(*agent_);
  save_sac_model(model_stem(), *agent_, info_, training, metrics);
  if (options_.save_replay_buffer) {
    Json description = info_to_json(info_);
    description["episodes"] = static_cast<std::int64_t>(episodes_);
    replay_.save(options_.output_directory + "/replay.safetensors", description);
  }
  report("done", 0, config_.train_steps, step_);
}

// ---- checkpoints -----------------------------------------------------------------------------------------------

void SacTrainer::save_checkpoint() {
  std::vector<TensorView> tensors;
  auto add_vector = [&](const std::string& name, const VectorF& v) {
    tensors.push_back({name, DType::kF32, {static_cast<std::int64_t>(v.size())}, v.data()});
  };
  SacAgent& a = *agent_;
  add_vector("actor.parameters", a.actor().parameters());
  add_vector("optimizer.actor.m", a.actor_optimizer().first_moment());
  add_vector("optimizer.actor.v", a.actor_optimizer().second_moment());
  Json optimizer_steps = Json::object();
  optimizer_steps["actor"] = static_cast<std::int64_t>(a.actor_optimizer().steps());
  Json critic_steps = Json::array();
  for (int h = 0; h < a.num_critics(); ++h) {
    const std::string c = "critic." + std::to_string(h);
    add_vector(c + ".parameters", a.critic(h).parameters());
    add_vector("optimizer." + c + ".m", a.critic_optimizer(h).first_moment());
    add_vector("optimizer." + c + ".v", a.critic_optimizer(h).second_moment());
    critic_steps.push_back(static_cast<std::int64_t>(a.critic_optimizer(h).steps()));
  }
  optimizer_steps["critics"] = critic_steps;
  optimizer_steps["temperature"] = static_cast<std::int64_t>(a.temperature_optimizer().steps());
  const float log_alpha = a.log_temperature();
  tensors.push_back({"log_temperature", DType::kF32, {1}, &log_alpha});
  add_vector("optimizer.temperature.m", a.temperature_optimizer().first_moment());
  add_vector("optimizer.temperature.v", a.temperature_optimizer().second_moment());
  for (const TensorView& t : replay_.tensor_views("replay.")) tensors.push_back(t);

  std::map<std::string, std::string> meta = replay_.metadata("replay.");
  meta["format"] = kCheckpointFormat;
  meta["format_version"] = std::to_string(kCheckpointVersion);
  meta["config"] = config_to_json(config_).dump();
  meta["environment"] = info_to_json(info_).dump();
  meta["git_revision"] = build_git_revision();
  Json state = Json::object();
  state["step"] = static_cast<std::int64_t>(step_);
  state["episodes"] = static_cast<std::int64_t>(episodes_);
  state["warmup_done"] = warmup_done_;
  state["optimizer_steps"] = optimizer_steps;
  Json acc = Json::object();
  acc["critic_loss"] = accumulator_.critic_loss;
  acc["actor_loss"] = accumulator_.actor_loss;
  acc["temperature"] = accumulator_.temperature;
  acc["entropy"] = accumulator_.entropy;
  acc["q_mean"] = accumulator_.q_mean;
  acc["successes"] = accumulator_.successes;
  acc["updates"] = static_cast<std::int64_t>(accumulator_.updates);
  acc["collected"] = static_cast<std::int64_t>(accumulator_.collected);
  state["accumulator"] = acc;
  meta["state"] = state.dump();
  meta["rng"] = rng_state(rng_);
  Json history = Json::object();
  Json train = Json::array(), eval = Json::array();
  for (const auto& r : training_log_) train.push_back(to_json(r));
  for (const auto& r : evaluations_) eval.push_back(to_json(r));
  history["train"] = train;
  history["eval"] = eval;
  meta["history"] = history.dump();
  write_safetensors(checkpoint_path(), tensors, meta);
  if (options_.after_checkpoint) options_.after_checkpoint(step_);
}

bool SacTrainer::resume() {
  const std::string path = checkpoint_path();
  if (!std::filesystem::exists(path)) return false;
  const SafetensorsFile file = SafetensorsFile::read(path);
  auto meta_json = [&](const std::string& key) {
    try {
      return Json::parse(file.metadata(key));
    } catch (const Json::exception& e) {  // parse_error, or out_of_range for a number that overflows
      throw FileFormatError(path + ": metadata '" + key + "': " + e.what());
    }
  };
  if (file.metadata("format") != kCheckpointFormat ||
      file.metadata("format_version") != std::to_string(kCheckpointVersion)) {
    throw FileFormatError(path + ": not a SAC checkpoint of format version " + std::to_string(kCheckpointVersion));
  }
  // The run must be the same one.
  const Json saved = meta_json("config");
  const Json current = config_to_json(config_);
  const Json saved_env = meta_json("environment");
  const Json current_env = info_to_json(info_);
  if (!saved.is_object() || !saved_env.is_object()) {
    throw FileFormatError(path + ": metadata 'config' and 'environment' must be JSON objects");
  }
  std::vector<std::string> diffs;
  for (const auto& [key, value] : current.items()) {
    if (kResumableKeys.count(key)) continue;
    const auto old = saved.find(key);
    if (old == saved.end()) {
      diffs.push_back("'" + key + "' is missing from the checkpoint");
    } else if (*old != value) {
      diffs.push_back("'" + key + "' is " + old->dump() + " in the checkpoint, " + value.dump() + " now");
    }
  }
  for (const auto& [key, value] : saved.items()) {
    if (!current.contains(key)) diffs.push_back("the checkpoint has unknown key '" + key + "'");
  }
  for (const auto& [key, value] : current_env.items()) {
    const auto old = saved_env.find(key);
    const bool missing = old == saved_env.end();
    if (missing || *old != value) {
      diffs.push_back("environment " + key + " is " + (missing ? std::string("missing") : old->dump()) +
                      " in the checkpoint, " + value.dump() + " now");
    }
  }
  if (!diffs.empty()) {
    std::string message = "cannot resume from " + path + ": ";
    for (std::size_t i = 0; i < diffs.size(); ++i) message += (i ? "; " : "") + diffs[i];
    throw FailedPreconditionError(message);
  }

  SacAgent& a = *agent_;
  const Json state = meta_json("state");
  try {
    auto read_vector = [&](const std::string& name, Eigen::Index n) {
      VectorF v(n);
      file.copy_to(name, DType::kF32, {static_cast<std::int64_t>(n)}, v.data());
      return v;
    };
    const Json& steps = state.at("optimizer_steps");
    const Eigen::Index na = a.actor().num_parameters();
    a.actor().parameters() = read_vector("actor.parameters", na);
    a.actor_optimizer().set_state(json_int(steps.at("actor")), read_vector("optimizer.actor.m", na),
                                  read_vector("optimizer.actor.v", na));
    for (int h = 0; h < a.num_critics(); ++h) {
      const std::string c = "critic." + std::to_string(h);
      const Eigen::Index nc = a.critic(h).num_parameters();
      a.critic(h).parameters() = read_vector(c + ".parameters", nc);
      a.critic_optimizer(h).set_state(json_int(steps.at("critics").at(static_cast<std::size_t>(h))),
                                      read_vector("optimizer." + c + ".m", nc), read_vector("optimizer." + c + ".v", nc));
    }
    a.set_log_temperature(read_vector("log_temperature", 1)[0]);
    a.temperature_optimizer().set_state(json_int(steps.at("temperature")), read_vector("optimizer.temperature.m", 1),
                                        read_vector("optimizer.temperature.v", 1));
    replay_ = ReplayBuffer::from_file(file, "replay.");
    set_rng_state(rng_, file.metadata("rng"));
    step_ = json_int(state.at("step"));
    episodes_ = json_int(state.at("episodes"));
    warmup_done_ = state.at("warmup_done").get<bool>();
    const Json& acc = state.at("accumulator");
    accumulator_.critic_loss = json_double(acc.at("critic_loss"));
    accumulator_.actor_loss = json_double(acc.at("actor_loss"));
    accumulator_.temperature = json_double(acc.at("temperature"));
    accumulator_.entropy = json_double(acc.at("entropy"));
    accumulator_.q_mean = json_double(acc.at("q_mean"));
    accumulator_.successes = json_double(acc.at("successes"));
    accumulator_.updates = json_int(acc.at("updates"));
    accumulator_.collected = json_int(acc.at("collected"));
    const Json history = meta_json("history");
    training_log_.clear();
    evaluations_.clear();
    for (const Json& r : json_array(history.at("train"))) training_log_.push_back(training_record_from_json(r));
    for (const Json& r : json_array(history.at("eval"))) evaluations_.push_back(evaluation_record_from_json(r));
  } catch (const Json::exception& e) {
    throw FileFormatError(path + ": " + e.what());
  } catch (const std::invalid_argument& e) {  // InvalidArgumentError from set_state/set_rng_state
    throw FileFormatError(path + ": " + e.what());
  }
  rewrite_csvs();
  return true;
}

}  // namespace stap::nn
