#include "planner_server/conversions.hpp"

#include <cmath>
#include <stdexcept>

#include "sim_server/conversions.hpp"
#include "skill_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/service_status.hpp"

namespace planner_server {

namespace msg = stap::msg;
namespace planning = stap::planning;

stap::WorldSnapshot snapshot_from_world_state(const msg::WorldState& state) {
  msg::WorldSnapshot snapshot = sim_server::to_message(stap::WorldSnapshot{});  // arm home, hand empty
  snapshot.state(state);
  return sim_server::from_message(snapshot);
}

stap::WorldSnapshot initial_snapshot(const msg::PlanRequest& request) {
  if (!request.initial_snapshot().state().objects().empty()) {
    try {
      return sim_server::from_message(request.initial_snapshot());
    } catch (const stap::InvalidArgumentError& e) {
      throw stap::InvalidArgumentError(std::string("initial_snapshot: ") + e.what());
    }
  }
  if (request.initial_state().objects().empty()) {
    throw stap::InvalidArgumentError("initial_state and initial_snapshot have no objects");
  }
  try {
    return snapshot_from_world_state(request.initial_state());
  } catch (const stap::InvalidArgumentError& e) {
    throw stap::InvalidArgumentError(std::string("initial_state: ") + e.what());
  }
}

std::vector<stap::SkeletonStep> skeleton_from_message(const std::vector<msg::SkillCall>& calls,
                                                      const std::string& field) {
  std::vector<stap::SkeletonStep> skeleton;
  for (std::size_t t = 0; t < calls.size(); ++t) {
    const std::string f = field + "[" + std::to_string(t) + "]";
    if (calls[t].skill().empty()) throw stap::InvalidArgumentError(f + ".skill is empty");
    for (std::size_t a = 0; a < calls[t].arguments().size(); ++a) {
      if (calls[t].arguments()[a].empty()) {
        throw stap::InvalidArgumentError(f + ".arguments[" + std::to_string(a) + "] is empty");
      }
    }
    skeleton.push_back({calls[t].skill(), calls[t].arguments()});
  }
  return skeleton;
}

msg::SkillCall to_message(const stap::SkeletonStep& step, const stap::ActionVector& action) {
  msg::SkillCall call;
  call.skill(step.skill);
  call.arguments(step.arguments);
  for (int i = 0; i < stap::kActionDimension; ++i) call.action()[static_cast<std::size_t>(i)] = action(i);
  return call;
}

std::vector<msg::SkillCall> to_message(const std::vector<stap::SkeletonStep>& skeleton) {
  std::vector<msg::SkillCall> out;
  for (const stap::SkeletonStep& step : skeleton) out.push_back(to_message(step, stap::ActionVector::Zero()));
  return out;
}

std::vector<stap::SkeletonStep> skeleton_of(const planning::PlanningProblem& problem) {
  std::vector<stap::SkeletonStep> out;
  for (const planning::PlanningStep& step : problem.steps) out.push_back(step.call);
  return out;
}

msg::PlanProgress to_message(const planning::PlanProgress& progress, const msg::RequestHeader& request,
                             unsigned step) {
  msg::PlanProgress m;
  m.client_id(request.client_id());
  m.sequence_number(request.sequence_number());
  m.step(step);
  m.iteration(static_cast<uint32_t>(progress.iteration));
  m.samples(progress.samples);
  m.best_predicted_success(progress.best_predicted_success);
  m.elapsed_s(progress.elapsed_s);
  return m;
}

planning::PlanStatus parse_plan_status(const std::string& name) {
  for (auto s : {planning::PlanStatus::kSolved, planning::PlanStatus::kTimeLimit, planning::PlanStatus::kCancelled}) {
    if (name == planning::asString(s)) return s;
  }
  return planning::PlanStatus::kFailed;
}

void throw_unless_ok(const msg::ReplyStatus& status, const std::string& where) {
  if (status.code() == msg::STATUS_OK) return;
  if (status.code() == msg::STATUS_INVALID_ARGUMENT) throw stap::InvalidArgumentError(where + ": " + status.message());
  throw stap::dds::ServiceError(status.code(), where + ": " + status.message());
}

stap::Observation observation_from_world_state(const msg::WorldState& state, const std::string& field) {
  return skill_server::scene_from_message(state, field).observation;
}

void fill_reply(const planning::PlanningProblem& problem, const planning::PlanResult& result, msg::PlanReply& reply) {
  reply.plan_status(planning::asString(result.status));
  reply.plan().clear();
  if (result.has_plan()) {
    for (int t = 0; t < problem.horizon(); ++t) {
      const stap::ActionVector action = result.actions.row(t);
      reply.plan().push_back(to_message(problem.steps[static_cast<std::size_t>(t)].call, action));
    }
  }
  reply.predicted_success(result.has_plan() ? result.predicted_success : 0.0);
  reply.q_mean(result.q_mean);
  reply.q_std(result.q_std);
  reply.predicted_states().clear();
  if (!result.predicted_states.empty()) {
    const skill_server::Scene scene =
        skill_server::scene_from_message(sim_server::to_world_state(problem.initial_snapshot), "initial_state");
    for (const stap::Observation& o : result.predicted_states) {
      reply.predicted_states().push_back(skill_server::to_world_state(scene, o));
    }
  }
  reply.planning_time_s(result.planning_time_s);
  reply.samples(result.samples);
  reply.iterations(static_cast<uint32_t>(result.iterations));
}

planning::PlanResult plan_result_from_reply(const planning::PlanningProblem& problem, const msg::PlanReply& reply) {
  planning::PlanResult result;
  result.status = parse_plan_status(reply.plan_status());
  const auto T = static_cast<std::size_t>(problem.horizon());
  if (!reply.plan().empty()) {
    if (reply.plan().size() != T || reply.q_mean().size() != T || reply.q_std().size() != T) {
      throw std::runtime_error("planner reply: plan, q_mean and q_std must have " + std::to_string(T) + " entries");
    }
    result.actions.resize(static_cast<Eigen::Index>(T), stap::kActionDimension);
    for (std::size_t t = 0; t < T; ++t) {
      for (int i = 0; i < stap::kActionDimension; ++i) {
        result.actions(static_cast<Eigen::Index>(t), i) = static_cast<float>(reply.plan()[t].action()[static_cast<std::size_t>(i)]);
      }
    }
  }
  result.predicted_success = reply.predicted_success();
  result.log_objective = reply.predicted_success() > 0 ? std::log(reply.predicted_success()) : -1e30;
  result.q_mean = reply.q_mean();
  result.q_std = reply.q_std();
  for (std::size_t i = 0; i < reply.predicted_states().size(); ++i) {
    result.predicted_states.push_back(
        observation_from_world_state(reply.predicted_states()[i], "predicted_states[" + std::to_string(i) + "]"));
  }
  result.planning_time_s = reply.planning_time_s();
  result.samples = reply.samples();
  result.iterations = static_cast<int>(reply.iterations());
  return result;
}

}  // namespace planner_server
