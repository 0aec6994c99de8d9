#include "stap_planning/skill_models.hpp"

#include <random>
#include <set>

#include "stap_core/errors.hpp"
#include "stap_core/normalization.hpp"

namespace stap::planning {

SkillSignatures::~SkillSignatures() = default;

const nn::SkillSignature& TableSkillSignatures::signature(const std::string& skill) const {
  std::string known;
  for (const nn::SkillSignature& s : nn::table_skill_signatures()) {
    if (s.name == skill) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw NotFoundError("unknown skill '" + skill + "' (known: " + known + ")");
}

PlanningProblem make_planning_problem(const WorldSnapshot& snapshot, const std::vector<SkeletonStep>& skeleton,
                                      const SkillSignatures& signatures) {
  if (skeleton.empty()) throw InvalidArgumentError("the skeleton is empty");
  PlanningProblem problem;
  problem.initial_snapshot = snapshot;
  problem.initial_observation = snapshot.observation();
  problem.num_object_rows = static_cast<int>(snapshot.objects.size());
  for (std::size_t t = 0; t < skeleton.size(); ++t) {
    const SkeletonStep& step = skeleton[t];
    const std::string where = "skeleton[" + std::to_string(t) + "] " + step.to_string();
    const nn::SkillSignature* signature = nullptr;
    try {
      signature = &signatures.signature(step.skill);
    } catch (const NotFoundError& e) {
      throw InvalidArgumentError(where + ": " + e.what());
    }
    const std::size_t max_args = signature->argument_types.size();
    if (step.arguments.size() < static_cast<std::size_t>(signature->min_arguments) ||
        step.arguments.size() > max_args) {
      throw InvalidArgumentError(where + ": " + step.skill + " takes " + std::to_string(signature->min_arguments) +
                                 (max_args > static_cast<std::size_t>(signature->min_arguments)
                                      ? " to " + std::to_string(max_args)
                                      : std::string()) +
                                 " arguments, got " + std::to_string(step.arguments.size()));
    }
    PlanningStep planned{step, {}};
    std::set<int> seen;
    for (const std::string& argument : step.arguments) {
      int row = 0;
      try {
        row = find_object_row(snapshot.objects, argument);
      } catch (const NotFoundError& e) {
        throw InvalidArgumentError(where + ": " + e.what());
      }
      if (!seen.insert(row).second) throw InvalidArgumentError(where + ": '" + argument + "' is repeated");
      planned.argument_rows.push_back(row);
    }
    problem.steps.push_back(std::move(planned));
  }
  return problem;
}

StateVector normalized_initial_state(const PlanningProblem& problem, const NormalizationTable& table) {
  const NormalizedObservation n = normalize(problem.initial_observation, table, problem.num_object_rows + 1);
  return Eigen::Map<const StateVector>(n.data());
}

Observation predicted_observation(const PlanningProblem& problem, const nn::RolloutResult& result, Eigen::Index row,
                                  const NormalizationTable& table) {
  const NormalizedObservation n = Eigen::Map<const NormalizedObservation>(result.best_states.row(row).data());
  return unnormalize(n, table, problem.num_object_rows + 1);
}

LibrarySkillModels::LibrarySkillModels(const nn::SkillLibrary& library, nn::ThreadPool* pool, Options options)
    : library_(library), options_(options), engine_(pool) {}

LibrarySkillModels::LibrarySkillModels(const nn::SkillLibrary& library, nn::ThreadPool* pool)
    : LibrarySkillModels(library, pool, Options{}) {}

LibrarySkillModels::~LibrarySkillModels() = default;

const nn::SkillSignature& LibrarySkillModels::signature(const std::string& skill) const {
  return library_.skill(skill).signature;
}

bool LibrarySkillModels::has_uncertainty(const PlanningProblem& problem) const {
  for (const PlanningStep& step : problem.steps) {
    if (!library_.skill(step.call.skill).uncertainty) return false;
  }
  return true;
}

std::string LibrarySkillModels::uncertainty_model(const PlanningProblem& problem) const {
  // One library has one model for every skill (kEnsemble also where a dataset skill falls back on its heads).
  return has_uncertainty(problem) ? nn::library_uncertainty_name(library_.options().uncertainty) : "none";
}

const NormalizationTable& LibrarySkillModels::normalization() const { return library_.options().normalization; }

void LibrarySkillModels::rollout(const PlanningProblem& problem, Eigen::Index batch, const float* actions,
                                 const RolloutQuery& query, nn::RolloutResult& result) {
  if (batch < 1 || batch > options_.max_batch) {
    throw InvalidArgumentError("batch " + std::to_string(batch) + " is outside 1.." + std::to_string(options_.max_batch));
  }
  nn::RolloutProblem rollout;
  rollout.initial_state = normalized_initial_state(problem, normalization());
  rollout.num_object_rows = problem.num_object_rows;
  for (const PlanningStep& step : problem.steps) {
    rollout.steps.push_back({&library_.skill(step.call.skill).rollout, step.argument_rows});
  }
  std::mt19937_64 shuffle(query.shuffle_seed);
  rollout.shuffle_rng = options_.shuffle_other_objects ? &shuffle : nullptr;
  nn::RolloutOptions options;
  options.top_k = query.top_k;
  options.compute_uncertainty = query.uncertainty;
  engine_.run(rollout, batch, actions, options, result);
}

}  // namespace stap::planning
