#pragma once

/// @file
/// What planner_server's plan service does, without DDS: validate a PlanRequest, build the planning problem,
/// run the requested planner over a SkillModels back-end and fill the PlanReply. The component
/// (planner_server.hpp) binds it to DDS; tests call it in-process.
///
/// Validation (stap::InvalidArgumentError naming the field, answered INVALID_ARGUMENT): method one of
/// stap::planning::planner_methods() except the oracle (it plans against a simulator: stap_eval runs it
/// in-process); preset a file of config/planners; 0 <= sample_budget <= max_sample_budget;
/// 0 <= timeout_s <= max_timeout_s, finite; the start state (finite numbers, at most 7 objects, known kinds,
/// unique names); the skeleton (1..max_steps steps, known skills, their arity, arguments that name distinct
/// objects of the state); an uncertainty model where the method needs one.

#include <atomic>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "stap_core/config.hpp"
#include "stap_interfaces/msg/Planner.h"
#include "stap_planning/planner_presets.hpp"

namespace planner_server {

struct PlannerServerConfig {
  std::string skills = "in_process";         ///< where the learned skills run: in_process | skill_server
  std::string library_directory = "models";  ///< in_process: the skill library (relative: working directory)
  std::string uncertainty = "none";          ///< in_process: none | ensemble | critic_heads | scod
  std::string scod_cache;                    ///< in_process, scod: factor cache ("" = the default)
  std::string skill_service = "skills";      ///< skill_server: its component name
  double skill_call_timeout_s = 30.0;        ///< skill_server: info wait and per rollout call
  int num_threads = 2;                       ///< in_process: rollout threads
  int max_batch = 16384;                     ///< in_process: plans per rollout (the planner checks its
                                             ///< time limit and cancel flag between rollouts)
  std::string planners_dir;                  ///< presets; "" = STAP_PLANNERS_DIR, then the installed ones
  double default_timeout_s = 60.0;           ///< a request's timeout_s = 0
  double max_timeout_s = 600.0;
  int max_sample_budget = 100000000;
  int max_steps = 16;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Choices;
    using stap::config::Range;
    a.field("skills", skills, "where the learned skills run", Choices{"in_process", "skill_server"});
    a.field("library_directory", library_directory, "in_process: skill library directory (models/)");
    a.field("uncertainty", uncertainty, "in_process: uncertainty model of Q",
            Choices{"none", "ensemble", "critic_heads", "scod"});
    a.field("scod_cache", scod_cache, "in_process: SCOD factor cache directory; empty: $STAP_SCOD_CACHE, "
            "~/.cache/stap/scod");
    a.field("skill_service", skill_service, "skill_server: the component name of the skill server");
    a.field("skill_call_timeout_s", skill_call_timeout_s, "skill_server: info wait and rollout call timeout",
            Range{0.1, 3600});
    a.field("num_threads", num_threads, "in_process: rollout threads", Range{1, 256});
    a.field("max_batch", max_batch, "in_process: plans per rollout; time limit and cancel are checked between",
            Range{1, 1 << 24});
    a.field("planners_dir", planners_dir, "planner presets directory; empty: STAP_PLANNERS_DIR, then installed");
    a.field("default_timeout_s", default_timeout_s, "planning time limit of a request with timeout_s 0",
            Range{0.001, 86400});
    a.field("max_timeout_s", max_timeout_s, "largest timeout_s a request may ask for", Range{0.001, 86400});
    a.field("max_sample_budget", max_sample_budget, "largest sample_budget a request may ask for",
            Range{1, 2000000000});
    a.field("max_steps", max_steps, "longest skeleton", Range{1, 64});
  }
};

class PlanningService {
 public:
  using ProgressSink = std::function<void(const stap::planning::PlanProgress&)>;

  /// `models` is borrowed and outlives the service.
  PlanningService(PlannerServerConfig config, stap::planning::SkillModels& models);

  /// Validates and plans. `cancel` (may be null) stops the planner (plan_status "cancelled").
  /// @throws stap::InvalidArgumentError (see the file comment); the back-end's errors.
  stap::msg::PlanReply plan(const stap::msg::PlanRequest& request, const std::atomic<bool>* cancel = nullptr,
                            const ProgressSink& progress = {});

  /// "" → "policy_cem"; @throws stap::InvalidArgumentError for an unknown method or the oracle.
  static std::string checked_method(const std::string& method);
  /// @throws stap::InvalidArgumentError unless 0 <= sample_budget <= max_sample_budget and
  ///         0 <= timeout_s <= max_timeout_s (finite).
  static void check_limits(long long sample_budget, double timeout_s, long long max_sample_budget,
                           double max_timeout_s);

 private:
  const stap::planning::PlannerPreset& preset(const std::string& name);

  PlannerServerConfig config_;
  stap::planning::SkillModels& models_;
  std::mutex presets_mutex_;
  std::map<std::string, stap::planning::PlannerPreset> presets_;
};

}  // namespace planner_server
