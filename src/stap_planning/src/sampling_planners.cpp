#include "stap_planning/sampling_planners.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "stap_core/errors.hpp"

namespace stap::planning {

namespace {

using Clock = std::chrono::steady_clock;

// A population of plans, [T, N, 4] row-major: element (t, b, k) at ((t·N) + b)·4 + k.
struct Population {
  int horizon = 0;
  Eigen::Index size = 0;
  std::vector<float> values;

  void resize(int T, Eigen::Index n) {
    horizon = T;
    size = n;
    values.resize(static_cast<std::size_t>(T * n * kActionDimension));
  }
  float* at(int t, Eigen::Index b) { return values.data() + (t * size + b) * kActionDimension; }
  const float* at(int t, Eigen::Index b) const { return values.data() + (t * size + b) * kActionDimension; }
  void set_plan(Eigen::Index b, const nn::MatrixF& plan) {
    for (int t = 0; t < horizon; ++t) std::copy_n(plan.row(t).data(), kActionDimension, at(t, b));
  }
  nn::MatrixF plan(Eigen::Index b) const {
    nn::MatrixF out(horizon, kActionDimension);
    for (int t = 0; t < horizon; ++t) std::copy_n(at(t, b), kActionDimension, out.row(t).data());
    return out;
  }
};

// Scores population samples [0, n) in chunks of the scorer's batch limit, checking the termination condition
// between chunks; unscored samples get kRemovedScore. Returns the number scored.
Eigen::Index score_population(PlanScorer& scorer, const PlanningProblem& problem, const Population& population,
                              Eigen::Index n, const PlanningTermination& termination, long long samples_before,
                              std::vector<double>& scores) {
  scores.assign(static_cast<std::size_t>(n), kRemovedScore);
  const Eigen::Index chunk = std::max<Eigen::Index>(1, scorer.max_batch());
  std::vector<float> buffer;
  std::vector<double> chunk_scores;
  Eigen::Index done = 0;
  while (done < n) {
    if (done > 0 && termination.reached(samples_before + done)) break;
    const Eigen::Index c = std::min(chunk, n - done);
    const float* data = population.values.data();
    if (c != population.size) {  // gather the chunk into its own [T, c, 4] block
      buffer.resize(static_cast<std::size_t>(population.horizon * c * kActionDimension));
      for (int t = 0; t < population.horizon; ++t) {
        std::copy_n(population.at(t, done), c * kActionDimension, buffer.data() + t * c * kActionDimension);
      }
      data = buffer.data();
    }
    scorer.score(problem, c, data, chunk_scores);
    std::copy(chunk_scores.begin(), chunk_scores.end(), scores.begin() + done);
    done += c;
  }
  return done;
}

PlanStatus stop_status(const PlanningTermination& termination, bool stopped_early) {
  if (!stopped_early) return PlanStatus::kSolved;
  return termination.cancelled() ? PlanStatus::kCancelled : PlanStatus::kTimeLimit;
}

long long scaled_samples(long long samples, bool scale, int horizon) {
  return scale ? samples * kActionDimension * horizon : samples;
}

void check_problem(const PlanningProblem& problem) {
  if (problem.steps.empty()) throw InvalidArgumentError("the planning problem has no steps");
}

// Draws every action of the population from N(mean, sigma²), clamped to [−1, 1]. `normal` is the caller's, so
// that a plan's draws form one sequence (the distribution keeps a spare value between calls).
void sample_gaussian(Population& population, const nn::MatrixF& mean, const nn::MatrixF& sigma, std::mt19937_64& rng,
                     std::normal_distribution<float>& normal) {
  for (int t = 0; t < population.horizon; ++t) {
    for (Eigen::Index b = 0; b < population.size; ++b) {
      float* a = population.at(t, b);
      for (int k = 0; k < kActionDimension; ++k) a[k] = std::clamp(mean(t, k) + sigma(t, k) * normal(rng), -1.0f, 1.0f);
    }
  }
}

void finish(PlanResult& result, PlanScorer& scorer, const PlanningProblem& problem, const Clock::time_point start) {
  if (result.has_plan()) scorer.describe(problem, result);
  result.planning_time_s = std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

SamplingPlanner::SamplingPlanner(std::string name, SkillModels& models, const ObjectiveConfig& objective,
                                 std::unique_ptr<PlanScorer> scorer)
    : name_(std::move(name)),
      models_(models),
      scorer_(scorer ? std::move(scorer) : std::make_unique<ModelScorer>(models, objective, 0)) {}

// ---- shooting -------------------------------------------------------------------------------------------------

ShootingPlanner::ShootingPlanner(std::string name, SkillModels& models, ShootingConfig config,
                                 std::unique_ptr<PlanScorer> scorer)
    : SamplingPlanner(std::move(name), models, config.objective, std::move(scorer)), config_(std::move(config)) {}

PlanResult ShootingPlanner::plan(const PlanningProblem& problem, const PlanningTermination& termination,
                                 std::uint64_t seed, const ProgressCallback& progress) {
  check_problem(problem);
  const Clock::time_point start = Clock::now();
  const int T = problem.horizon();
  scorer_->reseed(seed);  // a seed fixes the whole plan
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  const bool from_policy = config_.init == "policy";
  const nn::MatrixF mean = from_policy ? policy_plan(models_, problem, seed) : nn::MatrixF();
  const nn::MatrixF sigma = nn::MatrixF::Constant(T, kActionDimension, static_cast<float>(config_.sigma));

  const long long total = scaled_samples(config_.samples, config_.scale_samples_by_horizon, T);
  const Eigen::Index chunk = std::min<long long>(total, std::max<Eigen::Index>(1, scorer_->max_batch()));
  PlanResult result;
  Population population;
  std::vector<double> scores;
  bool stopped = false;
  int batch_index = 0;
  while (result.samples < total) {
    if (result.samples > 0 && termination.reached(result.samples)) {
      stopped = true;
      break;
    }
    const Eigen::Index n = std::min<long long>(chunk, total - result.samples);
    population.resize(T, n);
    if (from_policy) {
      sample_gaussian(population, mean, sigma, rng, normal);
    } else {
      for (float& v : population.values) v = uniform(rng);
    }
    if (from_policy && result.samples == 0) population.set_plan(0, mean);  // never worse than the policy
    const Eigen::Index scored = score_population(*scorer_, problem, population, n, termination, result.samples, scores);
    result.samples += scored;
    const auto best = std::max_element(scores.begin(), scores.begin() + scored);
    if (scored > 0 && *best > result.log_objective) {
      result.log_objective = *best;
      result.actions = population.plan(best - scores.begin());
    }
    ++batch_index;
    if (progress) {
      progress({batch_index, result.samples, std::exp(result.log_objective),
                std::chrono::duration<double>(Clock::now() - start).count(), scored > 0 ? *best : kRemovedScore});
    }
    if (scored < n) {
      stopped = true;
      break;
    }
  }
  result.iterations = batch_index;
  result.status = result.has_plan() ? stop_status(termination, stopped) : PlanStatus::kFailed;
  finish(result, *scorer_, problem, start);
  return result;
}

// ---- CEM ----------------------------------------------------------------------------------------------------

CemPlanner::CemPlanner(std::string name, SkillModels& models, CemConfig config, std::unique_ptr<PlanScorer> scorer)
    : SamplingPlanner(std::move(name), models, config.objective, std::move(scorer)), config_(std::move(config)) {
  if (config_.elites >= config_.samples) {
    throw InvalidArgumentError("CEM needs more samples (" + std::to_string(config_.samples) + ") than elites (" +
                               std::to_string(config_.elites) + ")");
  }
}

PlanResult CemPlanner::plan(const PlanningProblem& problem, const PlanningTermination& termination, std::uint64_t seed,
                            const ProgressCallback& progress) {
  check_problem(problem);
  const Clock::time_point start = Clock::now();
  const int T = problem.horizon();
  scorer_->reseed(seed);  // a seed fixes the whole plan
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);

  nn::MatrixF mean(T, kActionDimension);
  if (config_.init == "policy") {
    mean = policy_plan(models_, problem, seed);
  } else {
    for (int i = 0; i < mean.size(); ++i) mean.data()[i] = uniform(rng);
  }
  nn::MatrixF sigma = nn::MatrixF::Constant(T, kActionDimension, static_cast<float>(config_.initial_sigma));

  PlanResult result;
  Population population;
  std::vector<double> scores;
  std::vector<Eigen::Index> order;
  std::vector<nn::MatrixF> elites;
  const long long base = scaled_samples(config_.samples, config_.scale_samples_by_horizon, T);
  bool stopped = false;
  for (int iteration = 0; iteration < config_.iterations; ++iteration) {
    if (iteration > 0 && termination.reached(result.samples)) {
      stopped = true;
      break;
    }
    const long long wanted = static_cast<long long>(std::llround(base * std::pow(config_.population_decay, iteration)));
    const Eigen::Index n = std::max<long long>(wanted, config_.elites + 2);
    population.resize(T, n);
    sample_gaussian(population, mean, sigma, rng, normal);
    // The previous elites first, then the mean itself (reference §6, CEM loop step 2).
    Eigen::Index fixed = 0;
    if (config_.keep_elites) {
      for (const nn::MatrixF& e : elites) population.set_plan(fixed++, e);
    }
    population.set_plan(fixed, mean.unaryExpr([](float v) { return std::clamp(v, -1.0f, 1.0f); }));

    const Eigen::Index scored = score_population(*scorer_, problem, population, n, termination, result.samples, scores);
    result.samples += scored;
    order.resize(static_cast<std::size_t>(scored));
    std::iota(order.begin(), order.end(), 0);
    const Eigen::Index num_elites = std::min<Eigen::Index>(config_.elites, scored);
    std::partial_sort(order.begin(), order.begin() + num_elites, order.end(), [&](Eigen::Index a, Eigen::Index b) {
      return scores[static_cast<std::size_t>(a)] > scores[static_cast<std::size_t>(b)] ||
             (scores[static_cast<std::size_t>(a)] == scores[static_cast<std::size_t>(b)] && a < b);
    });
    if (num_elites > 0 && scores[static_cast<std::size_t>(order[0])] > result.log_objective) {
      result.log_objective = scores[static_cast<std::size_t>(order[0])];
      result.actions = population.plan(order[0]);
    }
    // New mean and std from the elites that were not removed.
    elites.clear();
    double elite_sum = 0.0;
    for (Eigen::Index i = 0; i < num_elites; ++i) {
      const double s = scores[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
      if (s > kRemovedScore) {
        elites.push_back(population.plan(order[static_cast<std::size_t>(i)]));
        elite_sum += s;
      }
    }
    result.iterations = iteration + 1;
    if (!elites.empty()) {
      nn::MatrixF elite_mean = nn::MatrixF::Zero(T, kActionDimension);
      for (const nn::MatrixF& e : elites) elite_mean += e;
      elite_mean /= static_cast<float>(elites.size());
      nn::MatrixF var = nn::MatrixF::Zero(T, kActionDimension);
      for (const nn::MatrixF& e : elites) var += (e - elite_mean).cwiseAbs2();
      var /= static_cast<float>(elites.size());
      sigma = var.cwiseSqrt().cwiseMax(static_cast<float>(config_.sigma_floor));
      mean = static_cast<float>(config_.momentum) * mean + static_cast<float>(1.0 - config_.momentum) * elite_mean;
    }
    if (progress) {
      progress({iteration + 1, result.samples, std::exp(result.log_objective),
                std::chrono::duration<double>(Clock::now() - start).count(),
                elites.empty() ? kRemovedScore : elite_sum / static_cast<double>(elites.size())});
    }
    if (scored < n) {
      stopped = true;
      break;
    }
  }
  result.status = result.has_plan() ? stop_status(termination, stopped) : PlanStatus::kFailed;
  finish(result, *scorer_, problem, start);
  return result;
}

// ---- greedy -------------------------------------------------------------------------------------------------

PlanResult GreedyPlanner::plan(const PlanningProblem& problem, const PlanningTermination& termination,
                               std::uint64_t seed, const ProgressCallback& progress) {
  check_problem(problem);
  const Clock::time_point start = Clock::now();
  PlanResult result;
  if (termination.cancelled()) {
    result.status = PlanStatus::kCancelled;
    return result;
  }
  result.actions = policy_plan(models_, problem, seed);
  result.samples = 1;
  result.iterations = 1;
  result.status = PlanStatus::kSolved;
  ModelScorer scorer(models_, {}, seed);
  finish(result, scorer, problem, start);
  result.log_objective = std::log(std::max(result.predicted_success, 1e-300));
  if (progress) progress({1, 1, result.predicted_success, result.planning_time_s, result.log_objective});
  return result;
}

}  // namespace stap::planning
