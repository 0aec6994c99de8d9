#include "skill_server/skill_service.hpp"

#include <chrono>
#include <cmath>
#include <random>

#include "skill_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_core/normalization.hpp"

namespace skill_server {

namespace msg = stap::msg;
namespace nn = stap::nn;
using stap::InvalidArgumentError;

namespace {

nn::SkillLibraryOptions library_options(const SkillServerConfig& config) {
  nn::SkillLibraryOptions o;
  o.uncertainty = nn::parse_library_uncertainty(config.uncertainty);
  o.scod_cache = config.scod_cache;
  return o;
}

// The normalised state in scene row order (what BatchedRollout starts from).
stap::StateVector normalized_scene(const Scene& scene, const stap::NormalizationTable& table) {
  const stap::NormalizedObservation n = stap::normalize(scene.observation, table, scene.num_object_rows + 1);
  return Eigen::Map<const stap::StateVector>(n.data());
}

const nn::LibrarySkill& skill_of(const nn::SkillLibrary& library, const msg::SkillCall& call, const std::string& field) {
  try {
    return library.skill(call.skill());
  } catch (const stap::NotFoundError& e) {
    throw InvalidArgumentError(field + ": " + e.what());
  }
}

}  // namespace

SkillService::SkillService(const SkillServerConfig& config)
    : config_(config),
      library_(nn::SkillLibrary::load(config.library_directory, library_options(config))),
      pool_(std::make_unique<nn::ThreadPool>(config.num_threads)),
      engine_(pool_.get()) {}

SkillService::~SkillService() = default;

msg::SkillLibraryInfo SkillService::info() const {
  msg::SkillLibraryInfo out;
  out.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::system_clock::now().time_since_epoch()).count());
  out.directory(config_.library_directory);
  out.model_revision(library_->revision());
  out.state_layout(library_->options().state_layout);
  out.normalization(nn::normalization_name(library_->options().normalization));
  out.max_batch(static_cast<uint32_t>(config_.max_batch));
  for (const std::string& name : library_->names()) {
    const nn::LibrarySkill& s = library_->skill(name);
    msg::SkillInfo i;
    i.name(name);
    i.argument_types(s.signature.argument_types);
    i.min_arguments(static_cast<uint32_t>(s.signature.min_arguments));
    i.state_dimension(stap::kStateDimension);
    i.action_dimension(stap::kActionDimension);
    i.uncertainty(s.uncertainty ? config_.uncertainty : "none");
    out.skills().push_back(i);
  }
  return out;
}

msg::PolicyActionReply SkillService::policy_action(const msg::PolicyActionRequest& request) {
  const Scene scene = scene_from_message(request.state(), "state");
  const nn::LibrarySkill& skill = skill_of(*library_, request.call(), "call");
  const std::vector<int> rows = argument_rows(scene, request.call(), skill.signature, "call");
  std::mt19937_64 shuffle(request.seed());
  const stap::StateVector state = stap::encode_policy_state(
      scene.observation, rows, config_.shuffle_other_objects ? &shuffle : nullptr, library_->options().normalization);
  const stap::ActionVector action = nn::policy_action(skill, state);
  nn::MatrixF input(1, stap::kStateDimension + stap::kActionDimension);
  input << state, action;
  float q = 1.0f;
  for (const nn::MlpF* critic : skill.rollout.critics) q = std::min(q, critic->predict(input)(0, 0));
  msg::PolicyActionReply reply;
  reply.header(request.header());
  for (int i = 0; i < stap::kActionDimension; ++i) reply.action()[static_cast<std::size_t>(i)] = action(i);
  reply.q_value(std::clamp(q, 0.0f, 1.0f));
  return reply;
}

msg::RolloutReply SkillService::rollout(const msg::RolloutRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  const Scene scene = scene_from_message(request.initial_state(), "initial_state");
  const auto& skeleton = request.skeleton();
  if (skeleton.empty() || skeleton.size() > static_cast<std::size_t>(config_.max_steps)) {
    throw InvalidArgumentError("skeleton has " + std::to_string(skeleton.size()) + " steps; 1.." +
                               std::to_string(config_.max_steps) + " are served");
  }
  const long long batch = request.batch();
  if (batch < 1 || batch > config_.max_batch) {
    throw InvalidArgumentError("batch " + std::to_string(batch) + " is outside 1.." + std::to_string(config_.max_batch));
  }
  if (request.top_k() > static_cast<uint32_t>(std::min<long long>(batch, config_.max_top_k))) {
    throw InvalidArgumentError("top_k " + std::to_string(request.top_k()) + " exceeds min(batch, max_top_k = " +
                               std::to_string(config_.max_top_k) + ")");
  }
  nn::RolloutProblem problem;
  problem.initial_state = normalized_scene(scene, library_->options().normalization);
  problem.num_object_rows = scene.num_object_rows;
  for (std::size_t t = 0; t < skeleton.size(); ++t) {
    const std::string field = "skeleton[" + std::to_string(t) + "]";
    const nn::LibrarySkill& skill = skill_of(*library_, skeleton[t], field);
    if (request.uncertainty() && !skill.uncertainty) {
      throw InvalidArgumentError(field + ": the library has no uncertainty model for '" + skill.signature.name +
                                 "' (parameter uncertainty: " + config_.uncertainty + ")");
    }
    problem.steps.push_back({&skill.rollout, argument_rows(scene, skeleton[t], skill.signature, field)});
  }
  const bool policy = request.action_source() == msg::ROLLOUT_ACTIONS_POLICY;
  if (!policy && request.action_source() != msg::ROLLOUT_ACTIONS_GIVEN) throw InvalidArgumentError("unknown action_source");
  const auto& actions = request.actions();
  if (!policy) {
    const std::size_t want = skeleton.size() * static_cast<std::size_t>(batch) * stap::kActionDimension;
    if (actions.size() != want) {
      throw InvalidArgumentError("actions has " + std::to_string(actions.size()) + " values; T·B·4 = " +
                                 std::to_string(want));
    }
    for (std::size_t i = 0; i < actions.size(); ++i) {
      if (!(std::abs(actions[i]) <= 1.0f)) {  // also false for NaN
        throw InvalidArgumentError("actions[" + std::to_string(i) + "] = " + std::to_string(actions[i]) +
                                   " is not in [-1, 1]");
      }
    }
  }
  std::mt19937_64 shuffle(request.seed());
  problem.shuffle_rng = config_.shuffle_other_objects ? &shuffle : nullptr;
  nn::RolloutOptions options;
  options.top_k = static_cast<int>(request.top_k());
  options.compute_uncertainty = request.uncertainty();

  std::lock_guard<std::mutex> lock(mutex_);
  engine_.run(problem, batch, policy ? nullptr : actions.data(), options, result_);
  msg::RolloutReply reply;
  reply.header(request.header());
  const auto T = static_cast<Eigen::Index>(skeleton.size());
  reply.log_success().assign(result_.log_success.data(), result_.log_success.data() + batch);
  reply.q_mean().assign(result_.q_mean.data(), result_.q_mean.data() + T * batch);
  reply.q_std().assign(result_.q_std.data(), result_.q_std.data() + T * batch);
  if (policy) reply.actions().assign(result_.actions.data(), result_.actions.data() + T * batch * stap::kActionDimension);
  for (int b : result_.best) reply.best().push_back(static_cast<uint32_t>(b));
  for (Eigen::Index r = 0; r < result_.best_states.rows(); ++r) {
    stap::NormalizedObservation n = Eigen::Map<const stap::NormalizedObservation>(result_.best_states.row(r).data());
    reply.best_states().push_back(
        to_world_state(scene, stap::unnormalize(n, library_->options().normalization, scene.num_object_rows + 1)));
  }
  reply.compute_time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return reply;
}

}  // namespace skill_server
