// <executive>/solve_v2: a task, a skeleton, or a goal (a TAMP problem of config/pddl or a PDDL goal over the
// scene). For a goal, task_planner_server enumerates the skeletons over the scene's symbolic state, every one
// is planned through planner_server (greedy: the first only), the highest predicted success wins (SCOD
// policy CEM: ties to the lower uncertainty), and the winner is executed closed loop, starting from its plan.

#include <chrono>
#include <cmath>
#include <optional>

#include "executive/candidates.hpp"
#include "executive/executive.hpp"
#include "executive/remote_planner.hpp"
#include "executive/sim_server_task.hpp"
#include "perception_source.hpp"
#include "planner_server/conversions.hpp"
#include "sim_server/conversions.hpp"
#include "solve_support.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/service_status.hpp"
#include "stap_interfaces/msg/TaskPlannerPubSubTypes.h"
#include "task_planner_server/pddl_files.hpp"

namespace executive {

namespace msg = stap::msg;
namespace planning = stap::planning;
using stap::InvalidArgumentError;

namespace {

// What a request asks for, checked before the world moves.
struct Goal {
  std::optional<stap::sim::TaskSpec> task;
  std::optional<task_planner_server::TampProblem> problem;
  std::vector<stap::SkeletonStep> skeleton;  // empty with a goal
  std::string goal, domain;
  unsigned max_depth = 0;
};

Goal checked_goal(const msg::SolveRequestV2& request, const ExecutiveConfig& config) {
  Goal g;
  if (!request.task().empty() && !request.problem().empty()) {
    throw InvalidArgumentError("give a task or a problem, not both");
  }
  if (!request.goal().empty() && !request.skeleton().empty()) {
    throw InvalidArgumentError("give a goal or a skeleton, not both");
  }
  if (!std::isfinite(request.task_planning_timeout_s()) || request.task_planning_timeout_s() < 0 ||
      request.task_planning_timeout_s() > config.max_timeout_s) {
    throw InvalidArgumentError("task_planning_timeout_s " + std::to_string(request.task_planning_timeout_s()) +
                               " is outside 0.." + std::to_string(config.max_timeout_s) + " (0: 10 s)");
  }
  g.skeleton = planner_server::skeleton_from_message(request.skeleton(), "skeleton");
  if (!request.problem().empty()) g.problem = task_planner_server::load_tamp_problem(request.problem(), config.pddl_dir);
  if (!request.task().empty()) g.task = stap::sim::load_task(request.task(), config.tasks_dir);
  g.goal = !request.goal().empty() ? request.goal() : g.problem && g.skeleton.empty() ? g.problem->goal : "";
  if (!g.goal.empty()) {
    g.domain = !request.domain().empty() ? request.domain() : g.problem ? g.problem->domain : "table";
    g.max_depth = request.max_depth() > 0 ? request.max_depth() : g.problem ? static_cast<unsigned>(g.problem->max_depth) : 0;
  } else if (g.task) {
    if (g.skeleton.empty()) {
      g.skeleton = task_skeleton(*g.task, request.seed());
    } else {
      check_skeleton_against_task(*g.task, g.skeleton);
    }
  } else if (g.skeleton.empty()) {
    throw InvalidArgumentError("give a task, a problem, a goal or a skeleton");
  }
  return g;
}

msg::SolveStatus episode_status(bool cancelled, bool success) {
  return cancelled ? msg::SOLVE_STATUS_CANCELLED : success ? msg::SOLVE_STATUS_SUCCEEDED : msg::SOLVE_STATUS_FAILED;
}

}  // namespace

msg::SolveReplyV2 Executive::solve_v2(const msg::SolveRequestV2& request) {
  const auto started = std::chrono::steady_clock::now();
  const ExecutiveConfig config = parameters_copy(config_);
  const std::lock_guard<std::mutex> one_at_a_time(solving_);
  const planner_server::CancellableRun::Scope running(run_);

  const RemotePlanner::Options planner_options = checked_planner_options(
      config, request.method(), request.preset(), request.sample_budget(), request.timeout_s());
  const Goal goal = checked_goal(request, config);
  const planning::TableSkillSignatures signatures;
  const bool given_scene = !goal.task && !goal.problem && !request.snapshot().state().objects().empty();
  const stap::WorldSnapshot given = given_scene ? sim_server::from_message(request.snapshot()) : stap::WorldSnapshot{};
  if (given_scene && !goal.skeleton.empty()) planning::make_planning_problem(given, goal.skeleton, signatures);

  SimServerTask& sim = sim_task(config);
  stap::WorldSnapshot start;
  at_stage([] { return std::string("setting up the scene, before planning"); }, [&] {
    if (goal.task) {
      start = sim.reset(request.task(), request.seed());
    } else if (goal.problem) {
      start = sim.reset_inline(goal.problem->scene_yaml, request.seed());
    } else if (given_scene) {
      sim.restore(given);
      start = given;
    } else {
      start = sim.snapshot();
    }
  });
  sim.mark_world();

  // From perception: plan from what the camera sees and observe through it; sim_server executes.
  std::optional<perception_server::PerceivedTask> perceived;
  if (request.initial_state_source() == msg::INITIAL_STATE_PERCEPTION) {
    perceived.emplace(participant(), sim, perception_options(config, request));
    start = perceived->observe(start);
  }
  stap::TaskSimulator& observed = perceived ? static_cast<stap::TaskSimulator&>(*perceived) : sim;

  msg::SolveReplyV2 reply;
  fill_reply_head(reply, request, planner_options, start);
  reply.problem(request.problem());
  reply.goal(goal.goal);
  reply.domain(goal.domain);
  reply.initial_state_source(request.initial_state_source());
  reply.chosen(-1);
  auto finish = [&]() -> msg::SolveReplyV2& {
    reply.total_time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    result_v2_->publish(reply);
    return reply;
  };

  // The candidates: the skeletons task planning proposes for the goal, or the one skeleton.
  std::vector<msg::TaskSkeleton> skeletons;
  if (!goal.goal.empty()) {
    msg::EnumerateRequest enumerate;
    enumerate.domain(goal.domain);
    enumerate.goal(goal.goal);
    enumerate.scene(sim_server::to_message(start));
    enumerate.max_depth(goal.max_depth);
    enumerate.max_skeletons(request.max_skeletons());
    enumerate.timeout_s(request.task_planning_timeout_s());
    stap::dds::ServiceClient<msg::EnumerateRequestPubSubType, msg::EnumerateReplyPubSubType> client(
        participant(), config.task_planner_service + "/enumerate");
    const msg::EnumerateReply planned = client.call(
        enumerate, {std::chrono::milliseconds(static_cast<long long>(config.task_planning_call_timeout_s * 1000)),
                    std::chrono::milliseconds(1000)});
    reply.task_planning_time_s(planned.time_s());
    reply.initial_symbolic_state(planned.initial_state());
    if (planned.status().code() == msg::STATUS_NOT_FOUND || planned.status().code() == msg::STATUS_TIMEOUT) {
      reply.status(stap::dds::make_status(planned.status().code(),
                                          config.task_planner_service + "/enumerate: " + planned.status().message()));
      reply.solve_status(msg::SOLVE_STATUS_NO_SKELETON);
      return finish();
    }
    planner_server::throw_unless_ok(planned.status(), config.task_planner_service + "/enumerate");
    skeletons = planned.skeletons();
    if (skeletons.front().steps().empty()) {
      // The goal holds already (the enumeration yields the empty skeleton first, and only then): nothing to do.
      msg::SkeletonCandidate done;
      done.plan_status("solved");
      done.predicted_success(1.0);
      done.chosen(true);
      reply.candidates().push_back(done);
      reply.chosen(0);
      reply.success(true);
      reply.subgoal_completion(1.0);
      reply.predicted_success(1.0);
      reply.solve_status(msg::SOLVE_STATUS_SUCCEEDED);
      return finish();
    }
  } else {
    msg::TaskSkeleton only;
    only.steps(planner_server::to_message(goal.skeleton));
    skeletons.push_back(only);
  }
  std::vector<std::vector<stap::SkeletonStep>> steps;
  std::vector<planning::PlanningProblem> problems;
  for (const msg::TaskSkeleton& s : skeletons) {
    steps.push_back(planner_server::skeleton_from_message(s.steps(), "candidate skeleton"));
    problems.push_back(planning::make_planning_problem(start, steps.back(), signatures));  // the skills' arities
  }

  // Plan every candidate from the same start with the same seed; greedy takes the first.
  // A sim_server that dies while the planner plans ends the plan at once (the solve cannot go on without it).
  RemotePlanner::Options watched = planner_options;
  watched.dependency_lost = [&sim] { return sim.lost(); };
  RemotePlanner planner(participant(), watched);
  auto progress = [&](const planning::PlanProgress& p) {
    progress_->publish(planner_server::to_message(p, request.header(), 0));
  };
  std::vector<planning::PlanResult> plans;
  std::vector<CandidateScore> scores;
  double planning_time = 0.0;
  bool cancelled = false;
  for (std::size_t i = 0; i < skeletons.size(); ++i) {
    if (i > 0 && !plans_every_candidate(planner_options.method)) break;
    planning::PlanningTermination termination;
    termination.cancel_flag(run_.flag());
    plans.push_back(at_stage(
        [&] { return "planning candidate " + std::to_string(i + 1) + " of " + std::to_string(skeletons.size()); },
        [&] { return planner.plan(problems[i], termination, request.seed(), progress); }));
    const planning::PlanResult& plan = plans.back();
    planning_time += plan.planning_time_s;
    scores.push_back({plan.has_plan(), plan.has_plan() ? plan.predicted_success : 0.0, plan_uncertainty(plan)});
    msg::SkeletonCandidate candidate;
    candidate.skeleton(skeletons[i]);
    msg::PlanReply filled;
    planner_server::fill_reply(problems[i], plan, filled);
    candidate.plan(filled.plan());
    candidate.plan_status(filled.plan_status());
    candidate.predicted_success(scores.back().predicted_success);
    candidate.uncertainty(scores.back().uncertainty);
    candidate.planning_time_s(plan.planning_time_s);
    reply.candidates().push_back(candidate);
    if (plan.status == planning::PlanStatus::kCancelled) {
      cancelled = true;
      break;
    }
  }
  reply.planning_time_s(planning_time);
  const int chosen = cancelled ? -1 : choose_candidate(scores, breaks_ties_by_uncertainty(planner_options.method));
  reply.chosen(chosen);
  if (chosen < 0) {
    reply.cancelled(cancelled);
    reply.solve_status(cancelled ? msg::SOLVE_STATUS_CANCELLED : msg::SOLVE_STATUS_FAILED);
    return finish();
  }
  const std::size_t c = static_cast<std::size_t>(chosen);
  reply.candidates()[c].chosen(true);
  planner_server::fill_reply(problems[c], plans[c], reply.first_plan());
  if (request.plan_only()) {
    reply.predicted_success(plans[c].predicted_success);
    reply.solve_status(msg::SOLVE_STATUS_PLANNED);
    return finish();
  }

  // Execute the winner: its first step from the plan that won, then closed loop (or open loop) on the rest.
  ReusedFirstPlan from_winner(planner, plans[c]);
  std::atomic<unsigned> step_index{0};
  auto step_progress = [&](const planning::PlanProgress& p) {
    progress_->publish(planner_server::to_message(p, request.header(), step_index.load()));
  };
  planning::ExecutionOptions options;
  options.closed_loop = !request.open_loop();
  options.seed = request.seed();
  const planning::EpisodeResult episode =
      at_stage([&] { return step_stage(steps[c], step_index.load()); }, [&] {
        return planning::execute_skeleton(observed, signatures, from_winner, steps[c], options, run_.flag(), step_progress,
                                          [&](const planning::ExecutedStep&) { ++step_index; });
      });
  fill_reply_episode(reply, episode);
  reply.solve_status(episode_status(episode.cancelled, episode.success()));
  if (!request.render_directory().empty()) {
    const std::string name = !request.problem().empty() ? request.problem() : !request.task().empty() ? request.task() : "solve";
    reply.frames(render(request.render_directory(), name + "_seed" + std::to_string(request.seed()), episode.states,
                        episode.steps, steps[c].size()));
  }
  return finish();
}

}  // namespace executive
