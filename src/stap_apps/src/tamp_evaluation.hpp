#pragma once

// The TAMP evaluation of reference §7 (Fig. 6): a TAMP problem of config/pddl (a scene distribution and a
// PDDL goal), per instance: the task planner's skeletons over the scene's symbolic state (stap_symbolic over
// task_planner_server's scene_problem, as task_planner/enumerate does), every one planned in-process with the
// method (greedy: the first only), the highest predicted success executed closed loop from its plan (SCOD
// policy CEM: ties to the lower uncertainty), as the executive's solve_v2 decides; and, on the same scene,
// the correct skeleton given, for the paired comparison. One CSV row per (problem, method, instance).

#include <cstdint>
#include <string>
#include <vector>

#include "evaluation.hpp"
#include "task_planner_server/pddl_files.hpp"

namespace stap::apps {

struct TampRecord {
  std::string problem, method;
  int instance = 0;
  std::uint64_t seed = 0;
  int candidates = 0;
  int chosen = -1;                     ///< index of the winner among the candidates (−1: no plan)
  std::string chosen_skeleton;         ///< "pick(hook, table) pull(red_box, hook) ..."
  bool direct = false;                 ///< the winner is the one-step skeleton ("pick the box directly")
  bool in_reach = true;                ///< the goal's object starts in the workspace (Hook Reach; else 1)
  bool touches_ood = false;            ///< the winner moves an object of the out-of-distribution zone
  double predicted_success = 0.0;      ///< the winner's plan
  double symbolic_time_s = 0.0;        ///< skeleton enumeration
  double geometric_time_s = 0.0;       ///< every candidate planned
  bool success = false;                ///< the winner executed closed loop
  int given_success = -1;              ///< the correct skeleton given on the same scene (−1: not run)
  /// Every planned candidate in order, "predicted/uncertainty" ("0.412/0.030 0.270/0.118"; "-" without a plan).
  std::string candidate_scores;
  double wall_time_s = 0.0;
};

std::string tamp_csv_header();
std::string to_csv_row(const TampRecord& r);
/// Rows of every file; a truncated last line (a killed run) is skipped. @throws std::runtime_error otherwise.
std::vector<TampRecord> read_tamp_csv(const std::string& path);

/// The correct skeleton of an instance, given for the paired comparison (empty: none is defined): Hook Reach
/// TAMP picks the box directly when it is in reach and fetches it with the hook otherwise; Constrained
/// Packing TAMP packs the in-distribution box.
std::vector<SkeletonStep> correct_skeleton(const std::string& problem, bool in_reach);

/// Runs one instance (scene seed as stap_eval run: the instance, advanced by 100000 when it cannot be
/// generated). @throws stap::InvalidArgumentError for an unknown method; sim::SceneGenerationError.
TampRecord run_tamp_episode(const task_planner_server::TampProblem& problem, const std::string& method,
                            int instance, bool run_given, const EvaluationContext& context);

/// Writes DIR/summary.csv, DIR/summary.md (task success with Wilson intervals, skeleton choices, times,
/// the targets) and DIR/task_success.png from the rows.
void write_tamp_report(const std::string& directory, const std::vector<TampRecord>& rows, const std::string& command);

}  // namespace stap::apps
