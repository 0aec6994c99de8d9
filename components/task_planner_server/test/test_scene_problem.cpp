// A scene's symbolic state from the geometric predicate evaluator: the generated scenes of the TAMP problems
// read back as the reference's PDDL initial states, the workspace atom follows the box, a held object is
// inhand, and a domain predicate without an evaluator is refused.

#include <gtest/gtest.h>

#include <algorithm>

#include "stap_sim/scene_generator.hpp"
#include "stap_symbolic/parser.hpp"
#include "task_planner_server/pddl_files.hpp"
#include "task_planner_server/scene_problem.hpp"

namespace task_planner_server {
namespace {

namespace symbolic = stap::symbolic;

bool has(const SceneProblem& p, const std::string& atom) {
  return std::find(p.atoms.begin(), p.atoms.end(), atom) != p.atoms.end();
}

TEST(SceneProblem, HookReachScenesReadAsTheReferenceInitialState) {
  const TampProblem tamp = load_tamp_problem("hook_reach_tamp");
  const symbolic::Domain domain = symbolic::parse_domain(read_pddl(tamp.domain));
  stap::sim::SceneGenerator generator(tamp.scene);
  int in_reach = 0;
  const int seeds = 20;
  for (int seed = 0; seed < seeds; ++seed) {
    const stap::sim::GeneratedScene scene = generator.generate(static_cast<std::uint64_t>(seed));
    const SceneProblem p = scene_problem(domain, scene.snapshot, tamp.goal);
    EXPECT_TRUE(has(p, "(on hook table)")) << seed;
    EXPECT_TRUE(has(p, "(on red_box table)")) << seed;
    EXPECT_TRUE(has(p, "(inworkspace hook)")) << seed;
    EXPECT_FALSE(has(p, "(inhand hook)"));
    const bool reach = stap::sim::holds({"inworkspace", {"red_box"}}, scene.objects);
    EXPECT_EQ(has(p, "(inworkspace red_box)"), reach) << seed;
    in_reach += reach;
    // The problem text parses as a problem of the domain, with the goal.
    const symbolic::Problem problem = symbolic::parse_problem(p.text, domain);
    EXPECT_EQ(problem.objects.size(), 3u);
  }
  // "Anywhere on the table": both cases occur.
  EXPECT_GT(in_reach, 0);
  EXPECT_LT(in_reach, seeds);
}

TEST(SceneProblem, ConstrainedPackingScenesStackCyanOnYellow) {
  const TampProblem tamp = load_tamp_problem("constrained_packing_tamp");
  const symbolic::Domain domain = symbolic::parse_domain(read_pddl(tamp.domain));
  stap::sim::SceneGenerator generator(tamp.scene);
  int reference = 0;
  for (int seed = 0; seed < 10; ++seed) {
    const stap::sim::GeneratedScene scene = generator.generate(static_cast<std::uint64_t>(seed));
    const SceneProblem p = scene_problem(domain, scene.snapshot, tamp.goal);
    const std::vector<std::string> expected{"(on blue_box table)", "(on cyan_box yellow_box)", "(on red_box table)",
                                            "(on yellow_box table)"};
    std::vector<std::string> atoms = p.atoms;
    std::sort(atoms.begin(), atoms.end());
    // A tipped box (tippable: probability 0.1 each) is on nothing: it cannot be picked as it lies.
    reference += atoms == expected;
    EXPECT_TRUE(has(p, "(on blue_box table)")) << seed;
  }
  EXPECT_GE(reference, 5);
}

TEST(SceneProblem, AHeldObjectIsInHand) {
  const symbolic::Domain domain = symbolic::parse_domain(read_pddl("table"));
  stap::sim::SceneGenerator generator(stap::sim::parse_task_spec(
      "name: held\nobjects: [table, rack, hook]\nskeleton: [place(hook, table)]\n"
      "initial_state: [aligned(rack), poslimit(rack), inworkspace(rack), on(rack, table), inhand(hook)]\n"));
  const stap::sim::GeneratedScene scene = generator.generate(0);
  const SceneProblem p = scene_problem(domain, scene.snapshot, "(on hook rack)");
  EXPECT_TRUE(has(p, "(inhand hook)"));
  EXPECT_FALSE(has(p, "(on hook table)"));
  EXPECT_TRUE(has(p, "(inworkspace rack)"));
  EXPECT_NE(p.text.find("rack - rack"), std::string::npos);
}

TEST(SceneProblem, APredicateWithoutAnEvaluatorIsRefused) {
  const symbolic::Domain domain = symbolic::parse_domain(
      "(define (domain d) (:types box) (:predicates (shiny ?a - box)) (:action a :parameters (?a - box)"
      " :precondition (shiny ?a) :effect (not (shiny ?a))))");
  stap::WorldSnapshot scene;
  scene.objects.push_back({"table", stap::ObjectKind::kTable, {}});
  try {
    scene_problem(domain, scene, "(and)");
    FAIL();
  } catch (const stap::InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("'shiny' has no geometric evaluator"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace task_planner_server
