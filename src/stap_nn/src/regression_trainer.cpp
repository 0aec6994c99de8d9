#include "stap_nn/regression_trainer.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "stap_core/errors.hpp"
#include "stap_nn/build_info.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/json_config.hpp"
#include "stap_nn/safetensors.hpp"

namespace stap::nn {

namespace {

constexpr const char* kFormat = "stap.regression_checkpoint";
const std::set<std::string> kResumableKeys = {"train_steps", "log_every", "eval_every", "checkpoint_every",
                                              "num_threads"};

std::string join_lines(const std::string& header, const std::vector<std::string>& rows) {
  std::string out = header + "\n";
  for (const std::string& r : rows) out += r + "\n";
  return out;
}

}  // namespace

RegressionTrainer::RegressionTrainer(RegressionConfig config, MlpF& network, const MatrixF& inputs,
                                     const MatrixF& targets, RegressionTrainerOptions options)
    : config_(config),
      net_(network),
      inputs_(inputs),
      targets_(targets),
      options_(std::move(options)),
      pool_(std::make_unique<ThreadPool>(config.num_threads)),
      adam_(network.num_parameters(), AdamOptions{config.learning_rate}),
      rng_(static_cast<std::uint64_t>(config.seed)) {
  const MlpArchitecture& a = network.architecture();
  if (inputs.rows() < 1 || inputs.rows() != targets.rows() || inputs.cols() != a.input_size ||
      targets.cols() != a.output_size) {
    throw InvalidArgumentError("regression data " + std::to_string(inputs.rows()) + "×" +
                               std::to_string(inputs.cols()) + " → " + std::to_string(targets.rows()) + "×" +
                               std::to_string(targets.cols()) + " does not fit MLP " + a.to_string());
  }
  ws_.reserve(a, config.batch_size, config.num_threads);
  batch_inputs_.resize(config.batch_size, a.input_size);
  batch_targets_.resize(config.batch_size, a.output_size);
}

std::string RegressionTrainer::checkpoint_path() const {
  return options_.output_directory + "/" + options_.name + ".checkpoint.safetensors";
}

double RegressionTrainer::update() {
  const Eigen::Index b = config_.batch_size;
  for (Eigen::Index i = 0; i < b; ++i) {
    const auto r = static_cast<Eigen::Index>(uniform_index(rng_, static_cast<std::uint64_t>(inputs_.rows())));
    batch_inputs_.row(i) = inputs_.row(r);
    batch_targets_.row(i) = targets_.row(r);
  }
  net_.forward(batch_inputs_, ws_, pool_.get());
  // loss = mean over the batch and the outputs (torch's MSELoss).
  output_gradient_ = ws_.output() - batch_targets_;
  const double loss = output_gradient_.squaredNorm() / double(output_gradient_.size());
  output_gradient_ *= 2.0f / float(output_gradient_.size());
  net_.backward(output_gradient_, ws_, BackwardOptions{true, false}, pool_.get());
  adam_.step(net_.parameters(), net_.gradients());
  return loss;
}

void RegressionTrainer::append(const std::string& file, const std::string& header, const std::string& line) {
  const std::string path = options_.output_directory + "/" + options_.name + "." + file;
  const bool fresh = !std::filesystem::exists(path);
  std::ofstream out(path, std::ios::app);
  if (fresh) out << header << "\n";
  out << line << "\n";
}

void RegressionTrainer::evaluate_now() {
  if (!options_.evaluate) return;
  last_evaluation_ = options_.evaluate(net_);
  std::ostringstream header, line;
  header << "step";
  line << step_;
  for (const auto& [key, value] : json_object(last_evaluation_).items()) {
    if (!value.is_number()) continue;
    header << "," << key;
    line << "," << value.get<double>();
  }
  eval_header_ = header.str();
  eval_rows_.push_back(line.str());
  append("eval.csv", eval_header_, eval_rows_.back());
}

void RegressionTrainer::train(std::int64_t stop_at_step) {
  const std::int64_t end = stop_at_step >= 0 ? std::min(stop_at_step, config_.train_steps) : config_.train_steps;
  using Clock = std::chrono::steady_clock;
  auto since = Clock::now();
  std::int64_t since_step = step_;
  while (step_ < end) {
    loss_sum_ += update();
    ++loss_count_;
    ++step_;
    if (step_ % config_.log_every == 0 || step_ == config_.train_steps) {
      const double loss = loss_sum_ / double(std::max<std::int64_t>(loss_count_, 1));
      train_rows_.push_back(std::to_string(step_) + "," + std::to_string(loss));
      append("train.csv", "step,loss", train_rows_.back());
      loss_sum_ = 0;
      loss_count_ = 0;
      if (options_.on_progress) {
        const double seconds = std::chrono::duration<double>(Clock::now() - since).count();
        RegressionProgress p;
        p.step = step_;
        p.total_steps = config_.train_steps;
        p.loss = loss;
        p.steps_per_second = seconds > 0 ? double(step_ - since_step) / seconds : 0;
        p.eta_seconds = p.steps_per_second > 0 ? double(config_.train_steps - step_) / p.steps_per_second : 0;
        options_.on_progress(p);
      }
    }
    const bool last = step_ == config_.train_steps;
    if ((config_.eval_every > 0 && step_ % config_.eval_every == 0) || last) evaluate_now();
    if ((config_.checkpoint_every > 0 && step_ % config_.checkpoint_every == 0) || last) save_checkpoint();
  }
  if (config_.train_steps == 0 && step_ == 0) evaluate_now();
}

void RegressionTrainer::save_checkpoint() {
  std::vector<TensorView> tensors;
  auto add = [&](const std::string& name, const VectorF& v) {
    tensors.push_back({name, DType::kF32, {static_cast<std::int64_t>(v.size())}, v.data()});
  };
  add("parameters", net_.parameters());
  add("adam.m", adam_.first_moment());
  add("adam.v", adam_.second_moment());
  Json state = Json::object();
  state["step"] = static_cast<std::int64_t>(step_);
  state["adam_steps"] = static_cast<std::int64_t>(adam_.steps());
  state["loss_sum"] = loss_sum_;
  state["loss_count"] = static_cast<std::int64_t>(loss_count_);
  state["train_rows"] = train_rows_;
  state["eval_rows"] = eval_rows_;
  state["eval_header"] = eval_header_;
  state["last_evaluation"] = last_evaluation_;
  write_safetensors(checkpoint_path(), tensors,
                    {{"format", kFormat},
                     {"config", config_to_json(config_).dump()},
                     {"identity", options_.identity.dump()},
                     {"architecture", net_.architecture().to_string()},
                     {"state", state.dump()},
                     {"rng", rng_state(rng_)},
                     {"git_revision", build_git_revision()}});
}

bool RegressionTrainer::resume() {
  const std::string path = checkpoint_path();
  if (!std::filesystem::exists(path)) return false;
  const SafetensorsFile file = SafetensorsFile::read(path);
  if (file.metadata("format") != kFormat) throw FileFormatError(path + ": not a regression checkpoint");
  std::vector<std::string> diffs;
  try {
    const Json saved = json_object(Json::parse(file.metadata("config")));
    const Json current = config_to_json(config_);
    for (const auto& [key, value] : current.items()) {
      const auto old = saved.find(key);
      const bool missing = old == saved.end();
      if (!kResumableKeys.count(key) && (missing || *old != value)) {
        diffs.push_back("'" + key + "' is " + (missing ? "missing" : old->dump()) + " there, " + value.dump() + " now");
      }
    }
    if (Json::parse(file.metadata("identity")) != options_.identity) {
      diffs.push_back("the data differ: " + file.metadata("identity") + " there, " + options_.identity.dump() + " now");
    }
    if (file.metadata("architecture") != net_.architecture().to_string()) {
      diffs.push_back("architecture " + file.metadata("architecture") + " there, " + net_.architecture().to_string() +
                      " now");
    }
    if (!diffs.empty()) {
      std::string message = "cannot resume from " + path + ": ";
      for (std::size_t i = 0; i < diffs.size(); ++i) message += (i ? "; " : "") + diffs[i];
      throw FailedPreconditionError(message);
    }
    const auto n = static_cast<std::int64_t>(net_.num_parameters());
    VectorF m(n), v(n);
    file.copy_to("parameters", DType::kF32, {n}, net_.parameters().data());
    file.copy_to("adam.m", DType::kF32, {n}, m.data());
    file.copy_to("adam.v", DType::kF32, {n}, v.data());
    const Json state = Json::parse(file.metadata("state"));
    adam_.set_state(json_int(state.at("adam_steps")), m, v);
    step_ = json_int(state.at("step"));
    loss_sum_ = json_double(state.at("loss_sum"));
    loss_count_ = json_int(state.at("loss_count"));
    train_rows_.clear();
    eval_rows_.clear();
    for (const Json& r : json_array(state.at("train_rows"))) train_rows_.push_back(r.get<std::string>());
    for (const Json& r : json_array(state.at("eval_rows"))) eval_rows_.push_back(r.get<std::string>());
    eval_header_ = state.at("eval_header").get<std::string>();
    last_evaluation_ = json_object(state.at("last_evaluation"));
    set_rng_state(rng_, file.metadata("rng"));
  } catch (const Json::exception& e) {
    throw FileFormatError(path + ": " + e.what());
  }
  // The logs restart from the checkpoint's history (rows written after it are dropped).
  write_file_atomically(options_.output_directory + "/" + options_.name + ".train.csv",
                        join_lines("step,loss", train_rows_));
  if (!eval_rows_.empty()) {
    write_file_atomically(options_.output_directory + "/" + options_.name + ".eval.csv",
                          join_lines(eval_header_, eval_rows_));
  }
  return true;
}

}  // namespace stap::nn
