#include "solve_support.hpp"

#include <cstdio>

#include "planner_server/conversions.hpp"
#include "planner_server/planning_service.hpp"
#include "stap_render/sequence.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/simulator_task.hpp"

namespace executive {

namespace msg = stap::msg;
namespace planning = stap::planning;

namespace {

std::string action_text(const stap::ActionVector& a) {
  char text[96];
  std::snprintf(text, sizeof text, "[%.2f, %.2f, %.2f, %.2f]", a(0), a(1), a(2), a(3));
  return text;
}

}  // namespace

RemotePlanner::Options checked_planner_options(const ExecutiveConfig& config, const std::string& method,
                                               const std::string& preset, long long sample_budget, double timeout_s) {
  RemotePlanner::Options options;
  options.service = config.planner_service;
  options.method = planner_server::PlanningService::checked_method(method);
  options.preset = preset.empty() ? "cpu" : preset;
  planning::load_planner_preset(options.preset);  // names the presets when it is unknown
  planner_server::PlanningService::check_limits(sample_budget, timeout_s, config.max_sample_budget, config.max_timeout_s);
  options.sample_budget = sample_budget;
  options.timeout_s = timeout_s > 0 ? timeout_s : config.plan_timeout_s;
  return options;
}

void check_skeleton_against_task(const stap::sim::TaskSpec& task, const std::vector<stap::SkeletonStep>& skeleton) {
  stap::WorldSnapshot names;
  for (const stap::sim::ObjectSlot& slot : task.objects) names.objects.push_back({slot.name, slot.kind, {}});
  planning::make_planning_problem(names, skeleton, planning::TableSkillSignatures());
}

// The skeleton of a task: its only variant's, or (a distribution) the variant sim_server draws for `seed`.
std::vector<stap::SkeletonStep> task_skeleton(const stap::sim::TaskSpec& task, std::uint64_t seed) {
  return stap::sim::skeleton_steps(task.variants.size() == 1 ? task.variants[0].skeleton
                                                             : stap::sim::SceneGenerator(task).generate(seed).skeleton);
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

std::string step_stage(const std::vector<stap::SkeletonStep>& skeleton, unsigned executed) {
  std::string text = "at step " + std::to_string(executed + 1) + " of " + std::to_string(skeleton.size());
  if (executed < skeleton.size()) text += " (" + skeleton[executed].to_string() + ")";
  return text;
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

}  // namespace executive
