#include "planner_server/planning_service.hpp"

#include <algorithm>
#include <cmath>

#include "planner_server/conversions.hpp"
#include "stap_core/errors.hpp"

namespace planner_server {

namespace msg = stap::msg;
namespace planning = stap::planning;
using stap::InvalidArgumentError;

PlanningService::PlanningService(PlannerServerConfig config, planning::SkillModels& models)
    : config_(std::move(config)), models_(models) {}

std::string PlanningService::checked_method(const std::string& method) {
  const std::string m = method.empty() ? "policy_cem" : method;
  const auto& known = planning::planner_methods();
  if (std::find(known.begin(), known.end(), m) == known.end()) {
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    throw InvalidArgumentError("method '" + m + "' is unknown (methods: " + list + ")");
  }
  if (planning::method_uses_simulator(m)) {
    throw InvalidArgumentError("method '" + m +
                               "' plans against a simulator; it is available in-process only (stap_eval)");
  }
  return m;
}

void PlanningService::check_limits(long long sample_budget, double timeout_s, long long max_sample_budget,
                                   double max_timeout_s) {
  if (sample_budget < 0 || sample_budget > max_sample_budget) {
    throw InvalidArgumentError("sample_budget " + std::to_string(sample_budget) + " is outside 0.." +
                               std::to_string(max_sample_budget) + " (0: the preset's sample counts)");
  }
  if (!std::isfinite(timeout_s) || timeout_s < 0 || timeout_s > max_timeout_s) {
    throw InvalidArgumentError("timeout_s " + std::to_string(timeout_s) + " is outside 0.." +
                               std::to_string(max_timeout_s) + " (0: the server's default)");
  }
}

const planning::PlannerPreset& PlanningService::preset(const std::string& name) {
  const std::string n = name.empty() ? "cpu" : name;
  std::lock_guard<std::mutex> lock(presets_mutex_);
  auto found = presets_.find(n);
  if (found == presets_.end()) {
    if (n.find('/') != std::string::npos || n.find(".yaml") != std::string::npos) {
      throw InvalidArgumentError("preset '" + n + "': give a preset name, not a path");
    }
    found = presets_.emplace(n, planning::load_planner_preset(n, config_.planners_dir)).first;
  }
  return found->second;
}

msg::PlanReply PlanningService::plan(const msg::PlanRequest& request, const std::atomic<bool>* cancel,
                                     const ProgressSink& progress) {
  const std::string method = checked_method(request.method());
  const planning::PlannerPreset& settings = preset(request.preset());
  check_limits(request.sample_budget(), request.timeout_s(), config_.max_sample_budget, config_.max_timeout_s);
  const stap::WorldSnapshot start = initial_snapshot(request);
  if (request.skeleton().empty() || request.skeleton().size() > static_cast<std::size_t>(config_.max_steps)) {
    throw InvalidArgumentError("skeleton has " + std::to_string(request.skeleton().size()) + " steps; 1.." +
                               std::to_string(config_.max_steps) + " are served");
  }
  const planning::PlanningProblem problem =
      planning::make_planning_problem(start, skeleton_from_message(request.skeleton(), "skeleton"), models_);
  planning::check_method_uncertainty(method, settings, models_, problem);
  planning::PlanningTermination termination;
  termination.time_limit(request.timeout_s() > 0 ? request.timeout_s() : config_.default_timeout_s);
  if (request.sample_budget() > 0) termination.sample_budget(request.sample_budget());
  termination.cancel_flag(cancel);
  std::unique_ptr<planning::Planner> planner = planning::make_planner(method, settings, models_);
  const planning::PlanResult result = planner->plan(problem, termination, request.seed(), progress);
  msg::PlanReply reply;
  reply.header(request.header());
  fill_reply(problem, result, reply);
  return reply;
}

}  // namespace planner_server
