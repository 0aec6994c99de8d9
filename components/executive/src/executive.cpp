#include "executive/executive.hpp"

#include <chrono>

#include "executive/journal_codec.hpp"
#include "executive/remote_planner.hpp"
#include "executive/sim_server_task.hpp"
#include "planner_server/conversions.hpp"
#include "sim_server/conversions.hpp"
#include "solve_support.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/component_registry.hpp"
#include "stap_dds/names.hpp"
#include "stap_planning/execution.hpp"
#include "stap_sim/task_spec.hpp"

namespace executive {

namespace msg = stap::msg;
namespace planning = stap::planning;

Executive::Executive(stap::dds::ComponentOptions options)
    : stap::dds::Component("executive::Executive", std::move(options)) {
  declare_parameters(&config_);
}

Executive::~Executive() { shut_down(); }

stap::dds::TransitionResult Executive::on_configure() {
  const ExecutiveConfig config = parameters_copy(config_);
  // The journal is read before the services exist, so the first resend already finds its entry.
  if (!config.journal_dir.empty()) {
    try {
      journal_ = std::make_unique<Journal>(config.journal_dir, kJournalKeep, validate_solve_entry,
                                           [this](const std::string& message) { log(message); });
    } catch (const std::exception& e) {
      return stap::dds::TransitionResult::failure("journal_dir " + config.journal_dir + ": " + e.what());
    }
    const Journal::Recovery& r = journal_->recovery();
    log("journal " + config.journal_dir + ": " + std::to_string(r.aborted) + " aborted, " + std::to_string(r.done) +
        " finished, " + std::to_string(r.rejected.size()) + " rejected, " + std::to_string(r.interrupted_writes) +
        " interrupted writes removed");
  }
  progress_ = std::make_unique<stap::dds::Publisher<msg::PlanProgressPubSubType>>(
      participant(), stap::dds::topic_name(name() + "/progress"), stap::dds::QosPreset::kEvents);
  result_ = std::make_unique<stap::dds::Publisher<msg::SolveReplyPubSubType>>(
      participant(), stap::dds::topic_name(name() + "/result"), stap::dds::QosPreset::kLatchedState);
  result_v2_ = std::make_unique<stap::dds::Publisher<msg::SolveReplyV2PubSubType>>(
      participant(), stap::dds::topic_name(name() + "/result_v2"), stap::dds::QosPreset::kLatchedState);
  stap::dds::ServiceOptions queue;
  queue.queue_capacity = static_cast<std::size_t>(config.queue_capacity);
  // Requests are journalled as they arrive (the intake), not when their turn comes: one waiting in the queue
  // when the executive dies is answered aborted after the restart, like the one that was running.
  solve_ = create_service<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(
      name() + "/solve",
      [this](const msg::SolveRequest& r) {
        return journal_run<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(
            journal_.get(), "solve", r, [this](const msg::SolveRequest& q) { return solve(q); });
      },
      queue,
      [this](const msg::SolveRequest& r) {
        return journal_intake<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(journal_.get(), "solve", r);
      });
  solve_v2_ = create_service<msg::SolveRequestV2PubSubType, msg::SolveReplyV2PubSubType>(
      name() + "/solve_v2",
      [this](const msg::SolveRequestV2& r) {
        return journal_run<msg::SolveRequestV2PubSubType, msg::SolveReplyV2PubSubType>(
            journal_.get(), "solve_v2", r, [this](const msg::SolveRequestV2& q) { return solve_v2(q); });
      },
      queue,
      [this](const msg::SolveRequestV2& r) {
        return journal_intake<msg::SolveRequestV2PubSubType, msg::SolveReplyV2PubSubType>(journal_.get(),
                                                                                          "solve_v2", r);
      });
  cancel_service_ = create_service<msg::CancelRequestPubSubType, msg::CancelReplyPubSubType>(
      name() + "/cancel", [this](const msg::CancelRequest& r) { return run_.cancel(r); });
  return stap::dds::TransitionResult::ok();
}

SimServerTask& Executive::sim_task(const ExecutiveConfig& config) {
  const std::chrono::milliseconds timeout(static_cast<long long>(config.sim_call_timeout_s * 1000));
  if (!sim_ || sim_->service() != config.sim_service) {
    sim_ = std::make_unique<SimServerTask>(participant(), config.sim_service, timeout);
  }
  sim_->set_timeout(timeout);
  sim_->forget_world();
  return *sim_;
}

stap::dds::TransitionResult Executive::on_cleanup() {
  run_.cancel_all();
  {
    const std::lock_guard<std::mutex> idle(solving_);
    sim_.reset();
  }
  cancel_service_.reset();
  solve_v2_.reset();
  solve_.reset();
  journal_.reset();  // after the services: no handler runs any more
  result_v2_.reset();
  result_.reset();
  progress_.reset();
  return stap::dds::TransitionResult::ok();
}

msg::SolveReply Executive::solve(const msg::SolveRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  const ExecutiveConfig config = parameters_copy(config_);
  const std::lock_guard<std::mutex> one_at_a_time(solving_);
  const planner_server::CancellableRun::Scope running(run_);

  // Everything that can be checked before the world moves.
  const RemotePlanner::Options planner_options = checked_planner_options(
      config, request.method(), request.preset(), request.sample_budget(), request.timeout_s());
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
      check_skeleton_against_task(task, skeleton);
    }
  } else if (skeleton.empty()) {
    throw stap::InvalidArgumentError("give a task or a skeleton");
  } else if (!given.objects.empty()) {
    planning::make_planning_problem(given, skeleton, signatures);  // before the given scene replaces the world
  }

  SimServerTask& sim = sim_task(config);
  stap::WorldSnapshot start;
  at_stage([] { return std::string("setting up the scene, before planning"); }, [&] {
    if (!request.task().empty()) {
      start = sim.reset(request.task(), request.seed());
    } else if (!given.objects.empty()) {
      sim.restore(given);
      start = given;
    } else {
      start = sim.snapshot();
    }
  });
  sim.mark_world();
  // Objects of the scene: the planning problem validates the skeleton against it (INVALID_ARGUMENT).
  const planning::PlanningProblem problem = planning::make_planning_problem(start, skeleton, signatures);

  // A sim_server that dies while the planner plans ends the plan at once (the solve cannot go on without it).
  RemotePlanner::Options watched = planner_options;
  watched.dependency_lost = [&sim] { return sim.lost(); };
  RemotePlanner planner(participant(), watched);
  std::atomic<unsigned> step_index{0};
  auto progress = [&](const planning::PlanProgress& p) {
    progress_->publish(planner_server::to_message(p, request.header(), step_index.load()));
  };

  msg::SolveReply reply;
  fill_reply_head(reply, request, planner_options, start);
  if (request.plan_only()) {
    planning::PlanningTermination termination;
    termination.cancel_flag(run_.flag());
    const planning::PlanResult plan = at_stage([&] { return "planning, " + step_stage(skeleton, 0); },
                                               [&] { return planner.plan(problem, termination, request.seed(), progress); });
    planner_server::fill_reply(problem, plan, reply.first_plan());
    reply.planning_time_s(plan.planning_time_s);
    reply.predicted_success(plan.has_plan() ? plan.predicted_success : 0.0);
    reply.cancelled(plan.status == planning::PlanStatus::kCancelled);
  } else {
    planning::ExecutionOptions options;
    options.closed_loop = !request.open_loop();
    options.seed = request.seed();
    const planning::EpisodeResult episode =
        at_stage([&] { return step_stage(skeleton, step_index.load()); }, [&] {
          return planning::execute_skeleton(sim, signatures, planner, skeleton, options, run_.flag(), progress,
                                            [&](const planning::ExecutedStep&) { ++step_index; });
        });
    planner_server::fill_reply(problem, episode.first_plan, reply.first_plan());
    fill_reply_episode(reply, episode);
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
