#pragma once

/// @file
/// Skills measured on held-out episodes (issue "The dataset pipeline", figures): for every episode, each skill
/// under test acts twice on the same scene — its deterministic policy action, and a planner-like action (the
/// policy mean plus N(0, σ²), clipped, as CEM samples around it) — and the outcome is recorded beside the
/// critic's prediction (clamp(min over heads), the planner's rule, and clamp(mean over heads)).
///
/// Feasibility: an episode is feasible when some action succeeds on it: one of the skills' own actions, or
/// one of up to `search_actions` actions of a search sampler (the dataset action sampler: heuristic + noise
/// and uniform), executed until one succeeds. The search runs on every episode, so its recall can be checked
/// where a skill succeeded (HeldOutSummary::search_recall): an episode left without a success is counted
/// infeasible, which under-counts feasibility where success needs luck the sampler rarely has.
///
/// Episode j uses seed derive_seed(config.seed, kHeldOutEpisodeStream, j) — unused by training (shards hash
/// (dataset seed, shard, j); SAC episodes use streams 1, 2 and 5) — and its noise comes from a stream of that
/// seed, so an episode's outcome does not depend on the others (resume is exact).

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_core/environment.hpp"
#include "stap_nn/json_values.hpp"
#include "stap_nn/skill_evaluation.hpp"
#include "stap_nn/skill_library.hpp"

namespace stap::data {

inline constexpr std::uint64_t kHeldOutEpisodeStream = 0x484f4c44ull;  // "HOLD"

struct HeldOutEvaluationConfig {
  int episodes = 1000;
  int search_actions = 100;
  double planner_noise = 0.3;
  int calibration_bins = 10;
  std::uint64_t seed = 20261216;

  /// @throws stap::ConfigError naming the bad field.
  void validate() const;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("episodes", episodes, "held-out episodes", Range{1, 10000000});
    a.field("search_actions", search_actions, "searched actions per episode without a success of the skills",
            Range{0, 100000});
    a.field("planner_noise", planner_noise, "sigma of the planner-like action noise, normalised units",
            Range{0.0, 2.0});
    a.field("calibration_bins", calibration_bins, "equal-width bins of the expected calibration error",
            Range{1, 1000});
    a.field("seed", seed, "seed of the held-out episodes");
  }
};

/// A skill model under test: its name in the reports and its loaded library skill (not owned).
struct SkillUnderTest {
  std::string name;
  const nn::LibrarySkill* skill = nullptr;
};

/// One action's outcome and the critic's predictions for it.
struct ActionOutcome {
  bool success = false;
  double q_min = 0;   ///< clamp(min_h Q_h, 0, 1)
  double q_mean = 0;  ///< mean_h clamp(Q_h, 0, 1)
  std::string failure;  ///< the failure reason's name ("" on success)
};

struct SkillEpisodeOutcome {
  ActionOutcome deterministic;
  ActionOutcome planner_like;
};

/// One held-out episode (a row of the evaluation's CSV).
struct HeldOutEpisode {
  int index = 0;
  std::uint64_t seed = 0;
  std::vector<SkillEpisodeOutcome> skills;  ///< in the order of the skills under test
  bool feasible = false;       ///< a skill's action or a searched one succeeded
  bool search_succeeded = false;
  int search_executions = 0;   ///< searched actions executed (up to and including the first success)
};

/// The seed of held-out episode `index`.
std::uint64_t held_out_episode_seed(const HeldOutEvaluationConfig& config, int index);

/// Draws a search action for the environment's current episode (after reset()).
using SearchSampler = std::function<ActionVector(std::mt19937_64& rng)>;

/// Runs episode `index` (see the file comment).
/// @throws stap::InvalidArgumentError for a skill without an actor or critics; what the environment throws.
HeldOutEpisode evaluate_held_out_episode(SkillEnvironment& environment, const SearchSampler& search,
                                         const std::vector<SkillUnderTest>& skills,
                                         const HeldOutEvaluationConfig& config, int index);

struct SkillHeldOutMetrics {
  std::string name;
  int episodes = 0;
  double success_rate = 0;           ///< deterministic policy, every episode
  int feasible_episodes = 0;
  double feasible_success_rate = 0;  ///< deterministic policy, feasible episodes (NaN without any)
  nn::CalibrationMetrics deterministic_min;  ///< clamp(min Q) at the deterministic actions
  nn::CalibrationMetrics planner_like_min;   ///< clamp(min Q) at the planner-like actions (the planner's Q)
  nn::CalibrationMetrics planner_like_mean;  ///< mean of the heads at the planner-like actions
};

struct HeldOutSummary {
  int episodes = 0;
  int feasible_episodes = 0;
  long search_executions = 0;
  /// Of the episodes where some skill's action succeeded, the share where the search found a success too
  /// (NaN without any): how far the search alone can be trusted to tell feasibility.
  double search_recall = 0;
  std::vector<SkillHeldOutMetrics> skills;
  nn::Json to_json() const;
};

/// Aggregates episodes (every one has an outcome per name). @throws stap::InvalidArgumentError otherwise.
HeldOutSummary summarize_held_out(const std::vector<HeldOutEpisode>& episodes, const std::vector<std::string>& names,
                                  int calibration_bins);

/// CSV of episodes: index, seed, feasible, search_succeeded, search_executions, then per skill `<name>.<det|noisy>.<field>`.
std::string held_out_csv_header(const std::vector<std::string>& names);
std::string held_out_csv_row(const HeldOutEpisode& episode);
/// Parses a row written by held_out_csv_row for `names`. @throws stap::InvalidArgumentError for a bad row.
HeldOutEpisode parse_held_out_csv_row(const std::string& line, std::size_t num_skills);

}  // namespace stap::data
