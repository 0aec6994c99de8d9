#include "tamp_evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "stap_planning/candidates.hpp"
#include "stap_planning/execution.hpp"
#include "stap_sim/simulator.hpp"
#include "stap_sim/simulator_task.hpp"
#include "stap_symbolic/enumerator.hpp"
#include "stap_symbolic/parser.hpp"
#include "stap_symbolic/task.hpp"
#include "task_planner_server/scene_problem.hpp"

namespace stap::apps {

namespace {

constexpr int kColumns = 18;

std::string fixed(double v, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string skeleton_text(const std::vector<SkeletonStep>& steps) {
  std::string out;
  for (const SkeletonStep& s : steps) out += (out.empty() ? "" : " ") + s.to_string();
  std::replace(out.begin(), out.end(), ',', ';');  // a CSV field
  return out;
}

// Every skeleton of at most max_depth actions that reaches the goal over the scene's symbolic state, in the
// enumerator's order (shortest first), as task_planner/enumerate answers it.
std::vector<std::vector<SkeletonStep>> enumerate_skeletons(const task_planner_server::TampProblem& problem,
                                                           const WorldSnapshot& scene,
                                                           std::vector<std::string>& initial_atoms) {
  const symbolic::Domain domain =
      symbolic::parse_domain(task_planner_server::read_pddl(problem.domain), problem.domain + ".pddl");
  const task_planner_server::SceneProblem text = task_planner_server::scene_problem(domain, scene, problem.goal);
  initial_atoms = text.atoms;
  const symbolic::Problem parsed = symbolic::parse_problem(text.text, domain, "<goal over the scene>");
  const symbolic::GroundTask task = symbolic::ground(domain, parsed);
  symbolic::EnumeratorOptions options;
  options.max_depth = problem.max_depth;
  options.deadline_s = 60;  // task_planner_server's default deadline
  symbolic::SkeletonEnumerator enumerator(task, options);
  std::vector<std::vector<SkeletonStep>> out;
  std::vector<int> plan;
  while (out.size() < 1000 && enumerator.next(plan) == symbolic::EnumerationStatus::Found) {
    std::vector<SkeletonStep> steps;
    for (const int a : plan) {
      const symbolic::GroundAction& action = task.actions[static_cast<std::size_t>(a)];
      SkeletonStep step;
      step.skill = domain.actions[static_cast<std::size_t>(action.schema)].name;
      for (const int o : action.arguments) step.arguments.push_back(parsed.objects[static_cast<std::size_t>(o)].name);
      steps.push_back(std::move(step));
    }
    out.push_back(std::move(steps));
  }
  return out;
}

// The objects of the out-of-distribution zone: inoodzone(x) of the problem's scene, and what stands on them.
std::set<std::string> ood_objects(const task_planner_server::TampProblem& problem) {
  std::set<std::string> ood;
  const auto& state = problem.scene.variants.front().initial_state;
  for (const auto& p : state) {
    if (p.name == "inoodzone") ood.insert(p.args.at(0));
  }
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& p : state) {
      if (p.name == "on" && ood.count(p.args.at(1)) && ood.insert(p.args.at(0)).second) grew = true;
    }
  }
  return ood;
}

}  // namespace

std::string tamp_csv_header() {
  return "problem,method,instance,seed,candidates,chosen,chosen_skeleton,direct,in_reach,touches_ood,"
         "predicted_success,symbolic_time_s,geometric_time_s,success,given_success,wall_time_s,candidate_scores,end";
}

std::string to_csv_row(const TampRecord& r) {
  std::ostringstream o;
  o << r.problem << ',' << r.method << ',' << r.instance << ',' << r.seed << ',' << r.candidates << ',' << r.chosen
    << ',' << r.chosen_skeleton << ',' << r.direct << ',' << r.in_reach << ',' << r.touches_ood << ','
    << fixed(r.predicted_success) << ',' << fixed(r.symbolic_time_s) << ',' << fixed(r.geometric_time_s) << ','
    << r.success << ',' << r.given_success << ',' << fixed(r.wall_time_s, 3) << ',' << r.candidate_scores << ",.";
  return o.str();
}

std::vector<TampRecord> read_tamp_csv(const std::string& path) {
  std::vector<TampRecord> out;
  std::ifstream in(path);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line.rfind("problem,", 0) == 0) continue;
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) f.push_back(field);
    if (f.size() != kColumns || f.back() != ".") {
      if (in.peek() == EOF) break;  // the last row of a killed run: it is run again
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected " + std::to_string(kColumns) + " fields");
    }
    try {
      TampRecord r;
      r.problem = f[0];
      r.method = f[1];
      r.instance = std::stoi(f[2]);
      r.seed = std::stoull(f[3]);
      r.candidates = std::stoi(f[4]);
      r.chosen = std::stoi(f[5]);
      r.chosen_skeleton = f[6];
      r.direct = f[7] == "1";
      r.in_reach = f[8] == "1";
      r.touches_ood = f[9] == "1";
      r.predicted_success = std::stod(f[10]);
      r.symbolic_time_s = std::stod(f[11]);
      r.geometric_time_s = std::stod(f[12]);
      r.success = f[13] == "1";
      r.given_success = std::stoi(f[14]);
      r.wall_time_s = std::stod(f[15]);
      r.candidate_scores = f[16];
      out.push_back(std::move(r));
    } catch (const std::logic_error&) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": malformed number");
    }
  }
  return out;
}

std::vector<SkeletonStep> correct_skeleton(const std::string& problem, bool in_reach) {
  if (problem == "hook_reach_tamp") {
    if (in_reach) return {{"pick", {"red_box", "table"}}};
    return {{"pick", {"hook", "table"}}, {"pull", {"red_box", "hook"}}, {"place", {"hook", "table"}},
            {"pick", {"red_box", "table"}}};
  }
  if (problem == "constrained_packing_tamp") return {{"pick", {"blue_box", "table"}}, {"place", {"blue_box", "rack"}}};
  return {};
}

TampRecord run_tamp_episode(const task_planner_server::TampProblem& problem, const std::string& method,
                            int instance, bool run_given, const EvaluationContext& context) {
  const auto started = std::chrono::steady_clock::now();
  TampRecord r;
  r.problem = problem.name;
  r.method = method;
  r.instance = instance;
  sim::SceneGenerator generator(sim::parse_task_spec(problem.scene_yaml, problem.source));
  sim::GeneratedScene scene;
  for (int attempt = 0;; ++attempt) {
    r.seed = static_cast<std::uint64_t>(instance) + 100000ull * static_cast<std::uint64_t>(attempt);
    try {
      scene = generator.generate(r.seed);
      break;
    } catch (const sim::SceneGenerationError&) {
      if (attempt == 4) throw;
    }
  }

  // Task planning over the scene's symbolic state.
  std::vector<std::string> atoms;
  const auto symbolic_started = std::chrono::steady_clock::now();
  const std::vector<std::vector<SkeletonStep>> skeletons = enumerate_skeletons(problem, scene.snapshot, atoms);
  r.symbolic_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - symbolic_started).count();
  r.candidates = static_cast<int>(skeletons.size());
  const bool has_workspace = std::any_of(atoms.begin(), atoms.end(),
                                         [](const std::string& a) { return a.rfind("(inworkspace ", 0) == 0; });
  if (has_workspace) {
    for (const std::string& object : {std::string("red_box"), std::string("blue_box")}) {
      if (problem.goal.find(object) == std::string::npos) continue;
      r.in_reach = r.in_reach && std::count(atoms.begin(), atoms.end(), "(inworkspace " + object + ")") > 0;
    }
  }

  // Every candidate planned from the same start with the same seed; greedy stops after the first.
  planning::LibrarySkillModels models(*context.library, context.pool);
  std::unique_ptr<planning::Planner> planner = planning::make_planner(method, context.preset, models);
  std::vector<planning::PlanResult> plans;
  for (const auto& steps : skeletons) {
    if (!plans.empty() && !planning::plans_every_candidate(method)) break;
    plans.push_back(planner->plan(planning::make_planning_problem(scene.snapshot, steps, models), {}, r.seed));
    const planning::PlanResult& p = plans.back();
    r.geometric_time_s += p.planning_time_s;
    r.candidate_scores += (r.candidate_scores.empty() ? "" : " ") +
                          (p.has_plan() ? fixed(p.predicted_success, 3) + "/" + fixed(planning::plan_uncertainty(p), 3) : "-");
  }
  // The winner: the executive's rule (stap_planning/candidates.hpp).
  std::vector<planning::CandidateScore> scores;
  for (const planning::PlanResult& p : plans) {
    scores.push_back({p.has_plan(), p.predicted_success, planning::plan_uncertainty(p)});
  }
  r.chosen = planning::choose_candidate(scores, planning::breaks_ties_by_uncertainty(method));

  auto execute = [&](const std::vector<SkeletonStep>& steps, planning::Planner& with) {
    sim::Simulator simulator;
    simulator.restore(scene.snapshot);
    simulator.set_seed(r.seed);
    sim::SimulatorTask world(simulator);
    planning::ExecutionOptions options;
    options.seed = r.seed;
    return planning::execute_skeleton(world, models, with, steps, options).success();
  };
  if (r.chosen >= 0) {
    const std::vector<SkeletonStep>& steps = skeletons[static_cast<std::size_t>(r.chosen)];
    r.chosen_skeleton = skeleton_text(steps);
    r.direct = steps.size() == 1;
    const std::set<std::string> ood = ood_objects(problem);
    for (const SkeletonStep& s : steps) {
      for (const std::string& a : s.arguments) r.touches_ood = r.touches_ood || ood.count(a) > 0;
    }
    r.predicted_success = plans[static_cast<std::size_t>(r.chosen)].predicted_success;
    planning::ReusedFirstPlan winner(*planner, plans[static_cast<std::size_t>(r.chosen)]);
    r.success = execute(steps, winner);
  }
  const std::vector<SkeletonStep> given = correct_skeleton(problem.name, r.in_reach);
  if (run_given && !given.empty()) r.given_success = execute(given, *planner) ? 1 : 0;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return r;
}

}  // namespace stap::apps
