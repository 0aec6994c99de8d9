#pragma once

// What both solve services of the executive (solve and solve_v2) share: the checked planner options of a
// request, a task's skeleton, executed steps as messages and the PNG frames of an execution.

#include <functional>
#include <string>
#include <vector>

#include "executive/executive.hpp"
#include "executive/remote_planner.hpp"
#include "sim_server/conversions.hpp"
#include "stap_dds/service_status.hpp"
#include "stap_interfaces/msg/Planner.h"
#include "stap_planning/execution.hpp"
#include "stap_sim/task_spec.hpp"

namespace executive {

/// The planner of a request: method ("" = policy_cem), preset ("" = cpu), budget and timeout (0 = the
/// executive's plan_timeout_s). @throws stap::InvalidArgumentError for an unknown method or preset, the
/// oracle, or limits out of range.
RemotePlanner::Options checked_planner_options(const ExecutiveConfig& config, const std::string& method,
                                               const std::string& preset, long long sample_budget, double timeout_s);

/// The skeleton of a task: its only variant's, or (a distribution) the variant sim_server draws for `seed`.
std::vector<stap::SkeletonStep> task_skeleton(const stap::sim::TaskSpec& task, std::uint64_t seed);

/// Checks `skeleton` against the task's object names before sim_server resets (INVALID_ARGUMENT).
void check_skeleton_against_task(const stap::sim::TaskSpec& task, const std::vector<stap::SkeletonStep>& skeleton);

stap::msg::ExecutedStep to_message(const stap::planning::ExecutedStep& step);

/// The fields both solve replies share: header, task, seed, method, preset and the initial snapshot.
template <class Reply, class Request>
void fill_reply_head(Reply& reply, const Request& request, const RemotePlanner::Options& planner,
                     const stap::WorldSnapshot& start) {
  reply.header(request.header());
  reply.task(request.task());
  reply.seed(request.seed());
  reply.method(planner.method);
  reply.preset(planner.preset);
  reply.initial_snapshot(sim_server::to_message(start));
}

/// The execution fields both solve replies share: executed, steps, success, sub-goals, predicted success,
/// cancelled.
template <class Reply>
void fill_reply_episode(Reply& reply, const stap::planning::EpisodeResult& episode) {
  reply.executed(true);
  for (const stap::planning::ExecutedStep& s : episode.steps) reply.steps().push_back(to_message(s));
  reply.success(episode.success());
  reply.subgoal_completion(episode.subgoal_completion());
  reply.predicted_success(episode.predicted_success());
  reply.cancelled(episode.cancelled);
}

/// Runs `work`. A component of the graph that died (UNAVAILABLE) or went silent (TIMEOUT) is rethrown with
/// the stage the solve had reached appended ("at step 2 of 3 (pick(hook, table))"): the reply names the
/// component (its service) and how far the solve got. `stage` is called only then.
template <class Work>
auto at_stage(const std::function<std::string()>& stage, Work&& work) -> decltype(work()) {
  try {
    return work();
  } catch (const stap::dds::ServiceError& e) {
    if (e.code() != stap::msg::STATUS_UNAVAILABLE && e.code() != stap::msg::STATUS_TIMEOUT) throw;
    throw stap::dds::ServiceError(e.code(), std::string(e.what()) + " [the solve stopped " + stage() + "]");
  }
}

/// "at step k of n (skill(args))" for the step after `executed` steps of `skeleton`.
std::string step_stage(const std::vector<stap::SkeletonStep>& skeleton, unsigned executed);

/// PNG frames of the executed plan: the start, then the state after every executed step.
std::vector<std::string> render(const std::string& directory, const std::string& prefix,
                                const std::vector<stap::WorldSnapshot>& states,
                                const std::vector<stap::planning::ExecutedStep>& steps, std::size_t skeleton_length);

}  // namespace executive
