#include "executive/executive.hpp"

#include <chrono>
#include <cstdio>

#include "executive/remote_planner.hpp"
#include "executive/sim_server_task.hpp"
#include "planner_server/conversions.hpp"
#include "planner_server/planning_service.hpp"
#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/component_registry.hpp"
#include "stap_dds/names.hpp"
#include "stap_planning/execution.hpp"
#include "stap_render/sequence.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/simulator_task.hpp"
#include "stap_sim/task_spec.hpp"

namespace executive {

namespace msg = stap::msg;
namespace planning = stap::planning;

namespace {

// The skeleton of a task: its only variant's, or (a distribution) the variant sim_server draws for `seed`.
std::vector<stap::SkeletonStep> task_skeleton(const stap::sim::TaskSpec& task, std::uint64_t seed) {
  return stap::sim::skeleton_steps(task.variants.size() == 1 ? task.variants[0].skeleton
                                                             : stap::sim::SceneGenerator(task).generate(seed).skeleton);
}

std::string action_text(const stap::ActionVector& a) {
  char text[96];
  std::snprintf(text, sizeof text, "[%.2f, %.2f, %.2f, %.2f]", a(0), a(1), a(2), a(3));
  return text;
}

msg::ExecutedStep to_message(const planning::ExecutedStep& step) {
  msg::ExecutedStep out;
  out.call(planner_server::to_message(step.call, step.action));
  out.predicted_q(step.predicted_q);
  out.q_std(step.q_std);
  out.reward(step.reward);
  out.failure_reason(step.failure_reason);
  out.failure_message(step.failure_message);
  out.planning_time_s(step.planning_time_s);
  out.plan_status(planning::asString(step.plan_status));
  return out;
}

// PNG frames of the executed plan: the start, then the state after every executed step.
std::vector<std::string> render(const std::string& directory, const std::string& prefix,
                                const std::vector<stap::WorldSnapshot>& states,
                                const std::vector<planning::ExecutedStep>& steps, std::size_t skeleton_length) {
  std::vector<stap::render::SequenceFrame> frames;
  frames.push_back({states.front(), prefix + ": initial scene", true, "", {}, {}});
  for (std::size_t t = 0; t < steps.size() && t + 1 < states.size(); ++t) {
    const planning::ExecutedStep& s = steps[t];
    const bool ok = s.reward > 0.5;
    char q[32];
    std::snprintf(q, sizeof q, " Q=%.2f", s.predicted_q);
    frames.push_back({states[t + 1],
                      std::to_string(t + 1) + "/" + std::to_string(skeleton_length) + " " + s.call.to_string() +
                          " a=" + action_text(s.action) + q,
                      ok, ok ? "" : s.failure_reason + ": " + s.failure_message, {}, {}});
  }
  return stap::render::write_sequence_pngs(frames, directory, prefix);
}

}  // namespace

Executive::Executive(stap::dds::ComponentOptions options)
    : stap::dds::Component("executive::Executive", std::move(options)) {
  declare_parameters(&config_);
}

Executive::~Executive() { shut_down(); }

stap::dds::TransitionResult Executive::on_configure() {
  const ExecutiveConfig config = parameters_copy(config_);
  progress_ = std::make_unique<stap::dds::Publisher<msg::PlanProgressPubSubType>>(
      participant(), stap::dds::topic_name(name() + "/progress"), stap::dds::QosPreset::kEvents);
  result_ = std::make_unique<stap::dds::Publisher<msg::SolveReplyPubSubType>>(
      participant(), stap::dds::topic_name(name() + "/result"), stap::dds::QosPreset::kLatchedState);
  stap::dds::ServiceOptions queue;
  queue.queue_capacity = static_cast<std::size_t>(config.queue_capacity);
  solve_ = create_service<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(
      name() + "/solve", [this](const msg::SolveRequest& r) { return solve(r); }, queue);
  cancel_service_ = create_service<msg::CancelRequestPubSubType, msg::CancelReplyPubSubType>(
      name() + "/cancel", [this](const msg::CancelRequest& r) { return run_.cancel(r); });
  return stap::dds::TransitionResult::ok();
}

stap::dds::TransitionResult Executive::on_cleanup() {
  run_.cancel_all();
  cancel_service_.reset();
  solve_.reset();
  result_.reset();
  progress_.reset();
  return stap::dds::TransitionResult::ok();
}

msg::SolveReply Executive::solve(const msg::SolveRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  const ExecutiveConfig config = parameters_copy(config_);
  const planner_server::CancellableRun::Scope running(run_);

  // Everything that can be checked before the world moves.
  RemotePlanner::Options planner_options;
  planner_options.service = config.planner_service;
  planner_options.method = planner_server::PlanningService::checked_method(request.method());
  planner_options.preset = request.preset().empty() ? "cpu" : request.preset();
  planning::load_planner_preset(planner_options.preset);  // names the presets when it is unknown
  planner_server::PlanningService::check_limits(request.sample_budget(), request.timeout_s(),
                                                config.max_sample_budget, config.max_timeout_s);
  planner_options.sample_budget = request.sample_budget();
  planner_options.timeout_s = request.timeout_s() > 0 ? request.timeout_s() : config.plan_timeout_s;
  std::vector<stap::SkeletonStep> skeleton = planner_server::skeleton_from_message(request.skeleton(), "skeleton");
  const planning::TableSkillSignatures signatures;
  const stap::WorldSnapshot given = request.task().empty() && !request.snapshot().state().objects().empty()
                                        ? sim_server::from_message(request.snapshot())
                                        : stap::WorldSnapshot{};
  if (!request.task().empty()) {
    const stap::sim::TaskSpec task = stap::sim::load_task(request.task(), config.tasks_dir);
    if (skeleton.empty()) {
      skeleton = task_skeleton(task, request.seed());
    } else {
      // A skeleton of its own is checked against the task's object names now, before sim_server resets.
      stap::WorldSnapshot names;
      for (const stap::sim::ObjectSlot& slot : task.objects) names.objects.push_back({slot.name, slot.kind, {}});
      planning::make_planning_problem(names, skeleton, signatures);
    }
  } else if (skeleton.empty()) {
    throw stap::InvalidArgumentError("give a task or a skeleton");
  } else if (!given.objects.empty()) {
    planning::make_planning_problem(given, skeleton, signatures);  // before the given scene replaces the world
  }

  SimServerTask sim(participant(), config.sim_service,
                    std::chrono::milliseconds(static_cast<long long>(config.sim_call_timeout_s * 1000)));
  stap::WorldSnapshot start;
  if (!request.task().empty()) {
    start = sim.reset(request.task(), request.seed());
  } else if (!given.objects.empty()) {
    sim.restore(given);
    start = given;
  } else {
    start = sim.snapshot();
  }
  // Objects of the scene: the planning problem validates the skeleton against it (INVALID_ARGUMENT).
  const planning::PlanningProblem problem = planning::make_planning_problem(start, skeleton, signatures);

  RemotePlanner planner(participant(), planner_options);
  std::atomic<unsigned> step_index{0};
  auto progress = [&](const planning::PlanProgress& p) {
    progress_->publish(planner_server::to_message(p, request.header(), step_index.load()));
  };

  msg::SolveReply reply;
  reply.header(request.header());
  reply.task(request.task());
  reply.seed(request.seed());
  reply.method(planner_options.method);
  reply.preset(planner_options.preset);
  reply.initial_snapshot(sim_server::to_message(start));
  if (request.plan_only()) {
    planning::PlanningTermination termination;
    termination.cancel_flag(run_.flag());
    const planning::PlanResult plan = planner.plan(problem, termination, request.seed(), progress);
    planner_server::fill_reply(problem, plan, reply.first_plan());
    reply.planning_time_s(plan.planning_time_s);
    reply.predicted_success(plan.has_plan() ? plan.predicted_success : 0.0);
    reply.cancelled(plan.status == planning::PlanStatus::kCancelled);
  } else {
    planning::ExecutionOptions options;
    options.closed_loop = !request.open_loop();
    options.seed = request.seed();
    const planning::EpisodeResult episode = planning::execute_skeleton(
        sim, signatures, planner, skeleton, options, run_.flag(), progress,
        [&](const planning::ExecutedStep&) { ++step_index; });
    planner_server::fill_reply(problem, episode.first_plan, reply.first_plan());
    reply.executed(true);
    for (const planning::ExecutedStep& s : episode.steps) reply.steps().push_back(to_message(s));
    reply.success(episode.success());
    reply.subgoal_completion(episode.subgoal_completion());
    reply.predicted_success(episode.predicted_success());
    reply.cancelled(episode.cancelled);
    reply.planning_time_s(episode.first_plan.planning_time_s);
    if (!request.render_directory().empty()) {
      const std::string prefix = (request.task().empty() ? std::string("solve") : request.task()) + "_seed" +
                                 std::to_string(request.seed());
      reply.frames(render(request.render_directory(), prefix, episode.states, episode.steps, skeleton.size()));
    }
  }
  reply.total_time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  result_->publish(reply);
  return reply;
}

}  // namespace executive

STAP_REGISTER_COMPONENT(executive::Executive, "executive::Executive", "executive")
