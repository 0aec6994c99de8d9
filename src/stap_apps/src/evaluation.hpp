#pragma once

// The planning evaluation of reference §7: episodes of (task, method, instance), one CSV row each, and their
// per-task-and-method summary (task success with a 95 % Wilson interval, sub-goal completion, predicted
// success, planning time of the first full plan, failures by step and reason).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "stap_nn/skill_library.hpp"
#include "stap_nn/thread_pool.hpp"
#include "stap_planning/planner_presets.hpp"
#include "stap_sim/scene_generator.hpp"

namespace stap::apps {

/// One evaluated episode: a row of episodes*.csv.
struct EpisodeRecord {
  std::string task;
  std::string method;
  int instance = 0;
  std::uint64_t seed = 0;             ///< the scene seed used (the instance, advanced when it cannot be generated)
  int skeleton_length = 0;
  bool success = false;
  double subgoal_completion = 0.0;
  double predicted_success = 0.0;     ///< ∏ predicted Q of the executed steps (closed loop), the plan's (open loop)
  double first_plan_predicted_success = 0.0;
  double first_plan_time_s = 0.0;
  std::string first_plan_status;
  int steps_executed = 0;
  int failed_step = -1;               ///< index of the failed step, −1 when none failed
  std::string failure_reason;         ///< of the failed step ("" when none; "planning_failed" if no plan)
  std::string rewards;                ///< "1 1 0"
  double wall_time_s = 0.0;
  std::string failure_message;        ///< the failed step's message, commas replaced by semicolons
};

/// CSV header and row (no field contains a comma: reasons are enum names, messages have theirs replaced).
/// Rows of the earlier 16-column layout (without failure_message) are read too.
std::string episode_csv_header();
std::string to_csv_row(const EpisodeRecord& r);
/// Reads every row of `path` (a missing file gives none). @throws std::runtime_error for a malformed row.
std::vector<EpisodeRecord> read_episode_csv(const std::string& path);

/// What an evaluation worker needs, loaded once.
struct EvaluationContext {
  const nn::SkillLibrary* library = nullptr;
  planning::PlannerPreset preset;
  nn::ThreadPool* pool = nullptr;  ///< rollout threads (null: single-threaded)
};

/// Runs one episode: generates the task's scene for `instance` (seed = instance; a seed that cannot be
/// generated advances by 100000, at most 4 times), plans `method` closed loop (open loop for the
/// simulator-scored oracle) and executes it in a fresh simulator.
/// @throws stap::InvalidArgumentError for an unknown method; sim::SceneGenerationError after 5 seeds.
EpisodeRecord run_episode(sim::SceneGenerator& generator, const std::string& method, int instance,
                          const EvaluationContext& context);

/// Per task and method.
struct SummaryRow {
  std::string task;
  std::string method;
  int episodes = 0;
  double success_rate = 0.0;
  double success_low = 0.0, success_high = 0.0;  ///< 95 % Wilson interval
  double subgoal_completion = 0.0;
  double predicted_success = 0.0;
  double plan_time_median_s = 0.0, plan_time_p90_s = 0.0;
  /// Oracle check: share of episodes whose first plan's predicted outcome (≥ 0.5) equals the executed one.
  double prediction_agreement = 0.0;
  /// "step k: reason" → count.
  std::map<std::string, int> failures;
};

/// Groups `records` by (task, method): tasks in the order they first appear, methods in planner_methods() order.
std::vector<SummaryRow> summarize(const std::vector<EpisodeRecord>& records);

/// 95 % Wilson score interval of `successes` out of `n` (n > 0).
std::pair<double, double> wilson_interval(int successes, int n);

void write_summary_csv(const std::string& path, const std::vector<SummaryRow>& rows);
void write_summary_markdown(const std::string& path, const std::vector<SummaryRow>& rows, const std::string& command);
/// Bar charts in the layout of the paper's Fig. 4 and 5: one group per task, one bar per method with its
/// 95 % interval (task success), and the same for sub-goal completion.
void write_summary_charts(const std::string& directory, const std::vector<SummaryRow>& rows);

}  // namespace stap::apps
