// config/pddl: every domain and problem parses, the TAMP problems load as scenes with a goal, bad files and
// names are refused with the reason.

#include <gtest/gtest.h>

#include "stap_core/errors.hpp"
#include "stap_symbolic/parser.hpp"
#include "stap_symbolic/task.hpp"
#include "task_planner_server/pddl_files.hpp"

namespace task_planner_server {
namespace {

namespace symbolic = stap::symbolic;

TEST(PddlFiles, EveryDomainAndProblemOfConfigParses) {
  const std::vector<std::string> names = list_pddl();
  for (const char* expected : {"table", "hook_reach", "hook_reach_tamp", "constrained_packing",
                               "constrained_packing_tamp", "template_valid", "template_invalid"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  int problems = 0;
  for (const std::string& name : names) {
    const std::string text = read_pddl(name);
    if (text.find("(domain ") != std::string::npos) {
      EXPECT_EQ(symbolic::parse_domain(text, name).name, name) << "a domain is named as its file";
    } else {
      const std::size_t at = text.find("(:domain ") + 9;
      const std::string domain_name = text.substr(at, text.find(')', at) - at);
      const symbolic::Domain domain = symbolic::parse_domain(read_pddl(domain_name), domain_name);
      EXPECT_EQ(symbolic::parse_problem(text, domain, name).name, name);
      ++problems;
    }
  }
  EXPECT_EQ(problems, 2);
}

TEST(PddlFiles, TampProblemsAreScenesWithAGoal) {
  EXPECT_EQ(list_tamp_problems(), (std::vector<std::string>{"constrained_packing_tamp", "hook_reach_tamp"}));
  const TampProblem hook = load_tamp_problem("hook_reach_tamp");
  EXPECT_EQ(hook.domain, "hook_reach");
  EXPECT_EQ(hook.goal, "(inhand red_box)");
  EXPECT_EQ(hook.max_depth, 4);
  ASSERT_EQ(hook.scene.objects.size(), 3u);
  ASSERT_EQ(hook.scene.variants.size(), 1u);
  EXPECT_TRUE(hook.scene.variants[0].skeleton.empty());
  EXPECT_EQ(hook.scene.variants[0].initial_state.size(), 5u);
  // The scene text is a task stap_sim reads (sim/reset's task_yaml).
  EXPECT_EQ(stap::sim::parse_task_spec(hook.scene_yaml).objects.size(), 3u);
  const TampProblem packing = load_tamp_problem("constrained_packing_tamp");
  EXPECT_EQ(packing.domain, "constrained_packing");
  EXPECT_NE(packing.goal.find("(or "), std::string::npos);
}

TEST(PddlFiles, BadFilesAndNamesAreRefusedWithTheReason) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] { read_pddl("nope"); }).find("there: constrained_packing"), std::string::npos);
  EXPECT_NE(message([] { read_pddl("../etc/passwd"); }).find("not a path"), std::string::npos);
  EXPECT_NE(message([] { load_tamp_problem("hook_reach_1"); }).find("no TAMP problem 'hook_reach_1'"), std::string::npos);
  const std::string scene = "name: t\ndomain: table\ngoal: (inhand red_box)\nobjects: [table, red_box]\n"
                            "initial_state: [on(red_box, table)]\n";
  EXPECT_NO_THROW(parse_tamp_problem(scene));
  EXPECT_NE(message([&] { parse_tamp_problem(scene + "skeleton: [pick(red_box, table)]\n", "t.yaml"); })
                .find("t.yaml:6: 'skeleton': a TAMP problem gives a goal instead of a skeleton"),
            std::string::npos);
  EXPECT_NE(message([] { parse_tamp_problem("name: t\ndomain: table\nobjects: [table, red_box]\n", "t.yaml"); })
                .find("missing 'goal'"),
            std::string::npos);
  // A scene error keeps its line: the TAMP keys are blanked, not removed.
  EXPECT_NE(message([] {
              parse_tamp_problem("name: t\ndomain: table\ngoal: (inhand red_box)\nobjects: [table, red_box]\n"
                                 "initial_state: [onn(red_box, table)]\n",
                                 "t.yaml");
            }).find("t.yaml:5"),
            std::string::npos);
}

}  // namespace
}  // namespace task_planner_server
