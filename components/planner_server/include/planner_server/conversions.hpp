#pragma once

/// Conversions between planner_server's messages (Planner.idl) and stap_planning's types, both directions:
/// the server reads PlanRequests and writes PlanReplies; its clients (the executive's remote planner) do the
/// reverse. Readers validate and throw stap::InvalidArgumentError naming the field.

#include <string>
#include <vector>

#include "stap_interfaces/msg/Planner.h"
#include "stap_planning/planner.hpp"

namespace planner_server {

/// The start of a PlanRequest: initial_snapshot when its state has objects, otherwise initial_state with the
/// arm at home and nothing in hand. @throws stap::InvalidArgumentError (sim_server::from_message's checks).
stap::WorldSnapshot initial_snapshot(const stap::msg::PlanRequest& request);

/// A WorldState read as a snapshot with the arm at home and nothing in hand (validated as above).
stap::WorldSnapshot snapshot_from_world_state(const stap::msg::WorldState& state);

/// @throws stap::InvalidArgumentError for an empty skill or argument name (`field` names the list).
std::vector<stap::SkeletonStep> skeleton_from_message(const std::vector<stap::msg::SkillCall>& calls,
                                                      const std::string& field);
std::vector<stap::msg::SkillCall> to_message(const std::vector<stap::SkeletonStep>& skeleton);
stap::msg::SkillCall to_message(const stap::SkeletonStep& step, const stap::ActionVector& action);
/// The skeleton of a problem.
std::vector<stap::SkeletonStep> skeleton_of(const stap::planning::PlanningProblem& problem);

/// Fills the plan fields of `reply` (plan_status ... iterations) from `result`.
void fill_reply(const stap::planning::PlanningProblem& problem, const stap::planning::PlanResult& result,
                stap::msg::PlanReply& reply);
/// The reverse of fill_reply. @throws std::runtime_error for a reply whose sizes do not match the problem.
stap::planning::PlanResult plan_result_from_reply(const stap::planning::PlanningProblem& problem,
                                                  const stap::msg::PlanReply& reply);

/// A planner's progress as a message about `request`'s plan (`step`: the skeleton step being planned).
stap::msg::PlanProgress to_message(const stap::planning::PlanProgress& progress,
                                   const stap::msg::RequestHeader& request, unsigned step = 0);

/// "solved" → PlanStatus::kSolved, ...; unknown names → kFailed.
stap::planning::PlanStatus parse_plan_status(const std::string& name);

/// Turns another component's error reply into an exception: INVALID_ARGUMENT → stap::InvalidArgumentError,
/// other codes → stap::dds::ServiceError with that code; `where` prefixes the message. OK returns.
void throw_unless_ok(const stap::msg::ReplyStatus& status, const std::string& where);

/// The observation of a WorldState with the rows of the problem's scene (as skill_server reads it).
/// @throws stap::InvalidArgumentError for a bad state.
stap::Observation observation_from_world_state(const stap::msg::WorldState& state, const std::string& field);

}  // namespace planner_server
