#include "planner_server/skill_server_models.hpp"

#include <algorithm>

#include "planner_server/conversions.hpp"
#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/names.hpp"
#include "stap_dds/service_status.hpp"
#include "stap_nn/model_file.hpp"

namespace planner_server {

namespace msg = stap::msg;
namespace nn = stap::nn;
namespace planning = stap::planning;

SkillServerModels::SkillServerModels(std::shared_ptr<stap::dds::Participant> participant, Options options)
    : options_(std::move(options)),
      info_topic_(participant, stap::dds::topic_name(options_.service + "/info"), stap::dds::QosPreset::kLatchedState),
      client_(participant, options_.service + "/rollout") {}

SkillServerModels::~SkillServerModels() = default;

const msg::SkillLibraryInfo& SkillServerModels::info() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (info_) return *info_;
  if (!info_topic_.wait_for_samples(1, options_.timeout)) {
    throw stap::dds::ServiceError(msg::STATUS_UNAVAILABLE, "no skill library info on '" + options_.service +
                                                               "/info' within " +
                                                               std::to_string(options_.timeout.count()) + " ms");
  }
  const msg::SkillLibraryInfo info = *info_topic_.latest();
  const std::string& name = info.normalization();
  if (name == nn::normalization_name(stap::NormalizationTable::head())) {
    normalization_ = stap::NormalizationTable::head();
  } else if (name == nn::normalization_name(stap::NormalizationTable::paper_era())) {
    normalization_ = stap::NormalizationTable::paper_era();
  } else {
    throw stap::dds::ServiceError(msg::STATUS_FAILED_PRECONDITION,
                                  "skill_server '" + options_.service + "' uses normalisation '" + name +
                                      "', which planner_server cannot rebuild");
  }
  for (const msg::SkillInfo& s : info.skills()) {
    signatures_.push_back({s.name(), s.argument_types(), static_cast<int>(s.min_arguments())});
  }
  info_ = info;
  return *info_;
}

const nn::SkillSignature& SkillServerModels::signature(const std::string& skill) const {
  info();
  std::string known;
  for (const nn::SkillSignature& s : signatures_) {
    if (s.name == skill) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw stap::NotFoundError("unknown skill '" + skill + "' (skill_server '" + options_.service + "' serves: " +
                            known + ")");
}

std::string SkillServerModels::uncertainty_model(const planning::PlanningProblem& problem) const {
  if (!has_uncertainty(problem)) return "none";
  std::vector<std::string> models;
  for (const planning::PlanningStep& step : problem.steps) {
    for (const msg::SkillInfo& s : info().skills()) {
      if (s.name() == step.call.skill && std::find(models.begin(), models.end(), s.uncertainty()) == models.end()) {
        models.push_back(s.uncertainty());
      }
    }
  }
  std::string out;
  for (const std::string& m : models) out += (out.empty() ? "" : " + ") + m;
  return out;
}

bool SkillServerModels::has_uncertainty(const planning::PlanningProblem& problem) const {
  for (const planning::PlanningStep& step : problem.steps) {
    bool found = false;
    for (const msg::SkillInfo& s : info().skills()) {
      if (s.name() == step.call.skill) found = s.uncertainty() != "none";
    }
    if (!found) return false;
  }
  return true;
}

Eigen::Index SkillServerModels::max_batch() const { return static_cast<Eigen::Index>(info().max_batch()); }

const stap::NormalizationTable& SkillServerModels::normalization() const {
  info();
  return normalization_;
}

void SkillServerModels::rollout(const planning::PlanningProblem& problem, Eigen::Index batch, const float* actions,
                                const planning::RolloutQuery& query, nn::RolloutResult& result) {
  if (batch < 1 || batch > max_batch()) {
    throw stap::InvalidArgumentError("batch " + std::to_string(batch) + " is outside 1.." + std::to_string(max_batch()));
  }
  const Eigen::Index T = problem.horizon();
  msg::RolloutRequest request;
  request.initial_state(sim_server::to_world_state(problem.initial_snapshot));
  request.skeleton(to_message(skeleton_of(problem)));
  request.action_source(actions == nullptr ? msg::ROLLOUT_ACTIONS_POLICY : msg::ROLLOUT_ACTIONS_GIVEN);
  request.batch(static_cast<uint32_t>(batch));
  if (actions != nullptr) request.actions().assign(actions, actions + T * batch * stap::kActionDimension);
  request.top_k(static_cast<uint32_t>(query.top_k));
  request.uncertainty(query.uncertainty);
  request.seed(query.shuffle_seed);
  const msg::RolloutReply reply = client_.call(request, {options_.timeout, std::chrono::milliseconds(1000)});
  throw_unless_ok(reply.status(), "skill_server '" + options_.service + "'");
  const std::size_t B = static_cast<std::size_t>(batch);
  const std::size_t steps = static_cast<std::size_t>(T);
  if (reply.log_success().size() != B || reply.q_mean().size() != steps * B || reply.q_std().size() != steps * B ||
      reply.best().size() > B || reply.best_states().size() != reply.best().size() * (steps + 1) ||
      (actions == nullptr && reply.actions().size() != steps * B * stap::kActionDimension)) {
    throw std::runtime_error("skill_server '" + options_.service + "': the rollout reply has the wrong sizes");
  }
  result.log_success = Eigen::Map<const nn::VectorF>(reply.log_success().data(), batch);
  result.q_mean = Eigen::Map<const nn::MatrixF>(reply.q_mean().data(), T, batch);
  result.q_std = Eigen::Map<const nn::MatrixF>(reply.q_std().data(), T, batch);
  if (actions == nullptr) {
    result.actions = Eigen::Map<const nn::MatrixF>(reply.actions().data(), T * batch, stap::kActionDimension);
  } else {
    result.actions.resize(0, stap::kActionDimension);
  }
  result.best.assign(reply.best().begin(), reply.best().end());
  result.best_states.resize(static_cast<Eigen::Index>(reply.best_states().size()), stap::kStateDimension);
  for (std::size_t r = 0; r < reply.best_states().size(); ++r) {
    const stap::Observation o = observation_from_world_state(reply.best_states()[r], "best_states");
    const stap::NormalizedObservation n = stap::normalize(o, normalization_, problem.num_object_rows + 1);
    result.best_states.row(static_cast<Eigen::Index>(r)) = Eigen::Map<const stap::StateVector>(n.data());
  }
}

}  // namespace planner_server
