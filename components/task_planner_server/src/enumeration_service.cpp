#include "task_planner_server/enumeration_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/service_status.hpp"
#include "stap_symbolic/enumerator.hpp"
#include "stap_symbolic/errors.hpp"
#include "stap_symbolic/parser.hpp"
#include "stap_symbolic/task.hpp"
#include "task_planner_server/pddl_files.hpp"
#include "task_planner_server/scene_problem.hpp"

namespace task_planner_server {

namespace msg = stap::msg;
namespace symbolic = stap::symbolic;
using stap::InvalidArgumentError;

namespace {

void check_text(const std::string& text, const char* field, int max_bytes) {
  if (text.size() > static_cast<std::size_t>(max_bytes)) {
    throw InvalidArgumentError(std::string(field) + " has " + std::to_string(text.size()) + " bytes; at most " +
                               std::to_string(max_bytes) + " are served");
  }
}

// The atoms that hold in `state`, fluent and static, sorted.
msg::SymbolicState symbolic_state(const symbolic::GroundTask& task, const symbolic::State& state) {
  msg::SymbolicState out;
  for (const symbolic::GroundAtom& atom : task.atoms) {
    if (task.atom_holds(atom, state)) out.atoms().push_back(task.atom_name(atom));
  }
  for (const std::vector<int>& key : task.static_facts) {
    symbolic::GroundAtom atom;
    atom.predicate = key.front();
    atom.objects.assign(key.begin() + 1, key.end());
    out.atoms().push_back(task.atom_name(atom));
  }
  std::sort(out.atoms().begin(), out.atoms().end());
  return out;
}

// The domain's name in a problem text: the symbol after "(:domain".
std::string domain_named_by(const std::string& problem_text) {
  const std::size_t at = problem_text.find(":domain");
  if (at == std::string::npos) return {};
  std::size_t begin = problem_text.find_first_not_of(" \t\r\n", at + 7);
  if (begin == std::string::npos) return {};
  const std::size_t end = problem_text.find_first_of(" \t\r\n()", begin);
  return problem_text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

}  // namespace

msg::EnumerateReply EnumerationService::enumerate(const msg::EnumerateRequest& request) const {
  const auto started = std::chrono::steady_clock::now();
  check_text(request.domain_text(), "domain_text", config_.max_text_bytes);
  check_text(request.problem_text(), "problem_text", config_.max_text_bytes);
  check_text(request.goal(), "goal", config_.max_text_bytes);
  const int given = !request.problem().empty() + !request.problem_text().empty() + !request.goal().empty();
  if (given != 1) {
    throw InvalidArgumentError("give exactly one of problem (a name of config/pddl), problem_text (PDDL) and goal "
                               "(a PDDL goal over the scene); got " + std::to_string(given));
  }
  if (!request.domain().empty() && !request.domain_text().empty()) {
    throw InvalidArgumentError("give domain (a name) or domain_text (PDDL), not both");
  }
  const int max_depth = request.max_depth() == 0 ? config_.default_max_depth : static_cast<int>(request.max_depth());
  if (max_depth > config_.max_depth_limit) {
    throw InvalidArgumentError("max_depth " + std::to_string(max_depth) + " is outside 1.." +
                               std::to_string(config_.max_depth_limit));
  }
  if (request.max_skeletons() > static_cast<std::uint32_t>(config_.max_skeletons_limit)) {
    throw InvalidArgumentError("max_skeletons " + std::to_string(request.max_skeletons()) + " is outside 0.." +
                               std::to_string(config_.max_skeletons_limit));
  }
  for (const auto& [field, value, limit] : {std::tuple<const char*, double, double>{"timeout_s", request.timeout_s(), 3600.0},
                                            {"deadline_s", request.deadline_s(), config_.max_deadline_s}}) {
    if (!std::isfinite(value) || value < 0 || value > limit) {
      throw InvalidArgumentError(std::string(field) + " " + std::to_string(value) + " is outside 0.." +
                                 std::to_string(limit) + " (0: the default)");
    }
  }

  // The problem text first: a named problem names its domain.
  std::string problem_text = request.problem_text();
  std::string problem_file = "<problem_text>";
  if (!request.problem().empty()) {
    problem_text = read_pddl(request.problem(), config_.pddl_dir);
    problem_file = request.problem() + ".pddl";
  }
  std::string domain_text = request.domain_text();
  std::string domain_file = "<domain_text>";
  if (domain_text.empty()) {
    std::string name = request.domain();
    if (name.empty()) name = request.goal().empty() ? domain_named_by(problem_text) : std::string("table");
    if (name.empty()) throw InvalidArgumentError(problem_file + ": the problem names no (:domain ...)");
    domain_text = read_pddl(name, config_.pddl_dir);
    domain_file = name + ".pddl";
  }
  const symbolic::Domain domain = symbolic::parse_domain(domain_text, domain_file);
  msg::EnumerateReply reply;
  if (!request.goal().empty()) {
    if (request.scene().state().objects().empty()) {
      throw InvalidArgumentError("a goal needs the scene it is over (scene.state.objects is empty)");
    }
    const SceneProblem scene = scene_problem(domain, sim_server::from_message(request.scene()), request.goal());
    problem_text = scene.text;
    problem_file = "<goal over the scene>";
  }
  const symbolic::Problem problem = [&] {
    try {
      return symbolic::parse_problem(problem_text, domain, problem_file);
    } catch (const symbolic::PddlError& e) {
      if (request.goal().empty()) throw;
      // The location is in the problem written around the goal: say which goal it was.
      throw InvalidArgumentError("goal '" + request.goal() + "': " + e.what());
    }
  }();
  const symbolic::GroundTask task = symbolic::ground(domain, problem);
  reply.domain_name(domain.name);
  reply.problem_name(problem.name);
  reply.initial_state(symbolic_state(task, task.initial));

  symbolic::EnumeratorOptions options;
  options.max_depth = max_depth;
  options.timeout_s = request.timeout_s() > 0 ? request.timeout_s() : config_.default_timeout_s;
  options.deadline_s = request.deadline_s() > 0 ? request.deadline_s() : config_.max_deadline_s;
  symbolic::SkeletonEnumerator enumerator(task, options);
  const std::size_t limit = request.max_skeletons() > 0 ? request.max_skeletons()
                                                        : static_cast<std::size_t>(config_.max_skeletons_limit);
  symbolic::EnumerationStatus status = symbolic::EnumerationStatus::Found;
  std::vector<int> plan;
  while (reply.skeletons().size() < limit) {
    status = enumerator.next(plan);
    if (status != symbolic::EnumerationStatus::Found) break;
    msg::TaskSkeleton skeleton;
    symbolic::State state = task.initial;
    for (const int a : plan) {
      const symbolic::GroundAction& action = task.actions[static_cast<std::size_t>(a)];
      msg::SkillCall call;
      call.skill(domain.actions[static_cast<std::size_t>(action.schema)].name);
      for (const int o : action.arguments) call.arguments().push_back(problem.objects[static_cast<std::size_t>(o)].name);
      skeleton.steps().push_back(call);
      state = task.apply(action, state);
      skeleton.states().push_back(symbolic_state(task, state));
    }
    reply.skeletons().push_back(std::move(skeleton));
  }
  const bool at_limit = status == symbolic::EnumerationStatus::Found;
  reply.enumeration_status(at_limit ? "limit" : symbolic::to_string(status));
  reply.expanded(enumerator.expanded());
  reply.generated(enumerator.generated());
  reply.time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  if (reply.skeletons().empty()) {
    const bool exhausted = status == symbolic::EnumerationStatus::Exhausted;
    reply.status(stap::dds::make_status(
        exhausted ? msg::STATUS_NOT_FOUND : msg::STATUS_TIMEOUT,
        (exhausted ? "no skeleton of at most " + std::to_string(max_depth) + " actions reaches the goal"
                   : "no skeleton found before the " + std::string(symbolic::to_string(status))) +
            " (" + std::to_string(reply.expanded()) + " nodes expanded, " + std::to_string(reply.generated()) +
            " generated)"));
  }
  return reply;
}

}  // namespace task_planner_server
