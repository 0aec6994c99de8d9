#pragma once

/// @file
/// What task_planner_server's enumerate service does, without DDS: read the domain and the problem (by name
/// from config/pddl, as PDDL text, or a goal over a scene), enumerate the skeletons that reach the goal as
/// the reference does (stap_symbolic's SkeletonEnumerator) and fill the reply with every skeleton and the
/// symbolic state after each of its steps. Tests call it in-process; the component binds it to DDS.
///
/// Answers: OK with the skeletons; NOT_FOUND (in the reply's status, with the search figures) when no
/// skeleton of at most max_depth actions reaches the goal; TIMEOUT when the time ran out before the first
/// one. Errors, thrown as stap::InvalidArgumentError (answered INVALID_ARGUMENT): PDDL the parser rejects
/// (its "file:line:column: ..." message), an unknown domain or problem name, neither or both of a problem
/// and a goal, a goal without a scene, a bad scene, max_depth or timeouts out of range, texts over
/// max_text_bytes.

#include <atomic>
#include <string>

#include "stap_core/config.hpp"
#include "stap_interfaces/msg/TaskPlanner.h"

namespace task_planner_server {

struct TaskPlannerConfig {
  std::string pddl_dir;            ///< "" = STAP_PDDL_DIR, then the installed config/pddl
  int default_max_depth = 4;       ///< a request's max_depth 0 (the reference's evaluation)
  int max_depth_limit = 8;
  double default_timeout_s = 10;   ///< per skeleton, a request's timeout_s 0 (the reference's)
  double max_deadline_s = 60;      ///< the whole enumeration, and a request's deadline_s 0
  int max_skeletons_limit = 1000;  ///< at most this many skeletons in a reply
  int max_text_bytes = 1 << 20;    ///< domain_text, problem_text, goal

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("pddl_dir", pddl_dir, "PDDL directory; empty: STAP_PDDL_DIR, then the installed config/pddl");
    a.field("default_max_depth", default_max_depth, "max_depth of a request that gives 0", Range{1, 64});
    a.field("max_depth_limit", max_depth_limit, "largest max_depth a request may ask for", Range{1, 64});
    a.field("default_timeout_s", default_timeout_s, "per-skeleton timeout of a request that gives 0", Range{0.001, 3600});
    a.field("max_deadline_s", max_deadline_s, "longest enumeration (and a request's deadline_s 0)", Range{0.001, 86400});
    a.field("max_skeletons_limit", max_skeletons_limit, "most skeletons in one reply", Range{1, 1000000});
    a.field("max_text_bytes", max_text_bytes, "largest domain_text, problem_text or goal", Range{1, 1 << 28});
  }
};

class EnumerationService {
 public:
  explicit EnumerationService(TaskPlannerConfig config) : config_(std::move(config)) {}

  /// @throws stap::InvalidArgumentError (see the file comment).
  stap::msg::EnumerateReply enumerate(const stap::msg::EnumerateRequest& request) const;

 private:
  TaskPlannerConfig config_;
};

}  // namespace task_planner_server
