#include "stap_nn/dynamics_trainer.hpp"

#include <filesystem>

#include "stap_core/errors.hpp"
#include "stap_nn/json_config.hpp"
#include "stap_nn/skill_model.hpp"

namespace stap::nn {

SkillEnvironmentInfo environment_from_description(const Json& description) {
  try {
    SkillEnvironmentInfo info;
    info.skill = description.at("skill").get<std::string>();
    info.state_layout = description.at("state_layout").get<std::string>();
    info.normalization = normalization_from_json(description.at("normalization"));
    info.simulator_preset = description.at("simulator_preset").get<std::string>();
    return info;
  } catch (const Json::exception& e) {
    throw FileFormatError(std::string("replay buffer description: ") + e.what());
  } catch (const std::invalid_argument& e) {  // InvalidArgumentError: a malformed normalisation table
    throw FileFormatError(std::string("replay buffer description: ") + e.what());
  }
}

DynamicsMetrics train_dynamics(const DynamicsConfig& config, const ReplayBuffer& buffer,
                               const SkillEnvironmentInfo& environment, const DynamicsTrainingOptions& options) {
  const DynamicsDataset all = successful_transitions(buffer);
  if (all.size() == 0) throw InvalidArgumentError("dynamics (" + environment.skill + "): no successful transition");
  DynamicsDataset train, holdout;
  split_dataset(all, config.holdout_fraction, static_cast<std::uint64_t>(config.training.seed) + 1, train, holdout);
  const MatrixF residuals = train.targets - train.inputs.leftCols(kStateDimension);

  MlpF net(dynamics_architecture(config.hidden_sizes));
  Rng init(static_cast<std::uint64_t>(config.training.seed));
  net.initialize_orthogonal(init, config.init_gain);
  std::filesystem::create_directories(options.output_directory);
  ThreadPool eval_pool(config.training.num_threads);
  RegressionTrainerOptions o;
  o.output_directory = options.output_directory;
  o.name = "dynamics";
  o.on_progress = options.on_progress;
  const DynamicsDataset& eval_set = holdout.size() > 0 ? holdout : train;
  o.evaluate = [&](const MlpF& model) {
    return evaluate_dynamics(model, eval_set, environment.normalization, &eval_pool).to_json();
  };
  o.identity["skill"] = environment.skill;
  o.identity["successful_transitions"] = static_cast<std::int64_t>(all.size());
  o.identity["hidden_sizes"] = Json(config.hidden_sizes);
  o.identity["holdout_fraction"] = config.holdout_fraction;
  o.identity["init_gain"] = config.init_gain;
  RegressionTrainer trainer(config.training, net, train.inputs, residuals, o);
  trainer.resume();
  trainer.train();
  const DynamicsMetrics metrics = evaluate_dynamics(net, eval_set, environment.normalization, &eval_pool);

  ModelManifest m = skill_manifest(kDynamicsKind, environment);
  m.settings["prediction"] = "residual: s' = clamp(s + f([s, a]), -0.5, 0.5)";
  m.settings["static_features_copied"] = true;
  m.settings["empty_rows"] = "copied (zero)";
  m.settings["action_input"] = "normalised action in [-1, 1]";
  m.training = config_to_json(config);
  m.training["train_transitions"] = static_cast<std::int64_t>(train.size());
  m.training["holdout_transitions"] = static_cast<std::int64_t>(holdout.size());
  m.training["steps_done"] = static_cast<std::int64_t>(trainer.step());
  m.metrics["holdout"] = metrics.to_json();
  save_model(options.output_directory + "/dynamics", m, {{kDynamicsNetwork, &net}});
  return metrics;
}

}  // namespace stap::nn
