// Task files: the shipped tasks load with the reference skeletons and predicates; bad files give errors
// naming the file, the line, the entry and the problem; tasks are found by name.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "stap_core/errors.hpp"
#include "stap_sim/task_spec.hpp"

namespace stap::sim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> strings(const std::vector<SkeletonAction>& skeleton) {
  std::vector<std::string> out;
  for (const SkeletonAction& a : skeleton) out.push_back(a.to_string());
  return out;
}

bool has(const std::vector<Predicate>& state, const std::string& text) {
  const Predicate p = parse_predicate(text);
  return std::find(state.begin(), state.end(), p) != state.end();
}

// Expects parse_task_spec(yaml) to throw a TaskSpecError whose message contains every fragment.
void expect_error(const std::string& yaml, const std::vector<std::string>& fragments) {
  try {
    parse_task_spec(yaml, "bad.yaml");
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const TaskSpecError& e) {
    const std::string message = e.what();
    for (const std::string& f : fragments) {
      EXPECT_NE(message.find(f), std::string::npos) << "'" << f << "' not in: " << message;
    }
  }
}

const std::string kGood = R"(name: demo
objects: [table, rack, hook, blue_box]
skeleton: [pick(hook, table), pull(blue_box, hook)]
initial_state: [on(rack, table), on(hook, table), on(blue_box, table), beyondworkspace(blue_box),
                nonblocking(blue_box, rack), free(blue_box)]
)";

TEST(TaskSpecFiles, EveryShippedTaskLoads) {
  const std::vector<std::string> names = list_tasks(source_tasks_dir());
  const std::vector<std::string> expected{"constrained_packing_1", "constrained_packing_2", "constrained_packing_3",
                                          "hook_reach_1",          "hook_reach_2",          "hook_reach_3",
                                          "rearrangement_push_1",  "rearrangement_push_2",  "rearrangement_push_3",
                                          "train_pick",            "train_place",           "train_pull",
                                          "train_push"};
  EXPECT_EQ(names, expected);
  for (const std::string& name : names) {
    const TaskSpec spec = load_task(name, source_tasks_dir());
    EXPECT_EQ(spec.name, name);
    EXPECT_EQ(spec.is_distribution(), name.rfind("train_", 0) == 0) << name;
    EXPECT_EQ(spec.objects.front().name, "table") << name;
  }
}

TEST(TaskSpecFiles, EvaluationTasksMatchTheReference) {
  const fs::path dir = source_tasks_dir();
  const TaskSpec hr1 = load_task("hook_reach_1", dir);
  ASSERT_EQ(hr1.variants.size(), 1u);
  EXPECT_EQ(strings(hr1.variants[0].skeleton),
            (std::vector<std::string>{"pick(hook, table)", "pull(blue_box, hook)", "place(hook, table)",
                                      "pick(blue_box, table)"}));
  const auto& s1 = hr1.variants[0].initial_state;
  EXPECT_EQ(s1.size(), 11u);
  for (const char* p : {"aligned(rack)", "poslimit(rack)", "inworkspace(rack)", "inworkspace(hook)",
                        "beyondworkspace(blue_box)", "free(hook)", "free(blue_box)", "nonblocking(blue_box, rack)",
                        "on(rack, table)", "on(hook, table)", "on(blue_box, table)"}) {
    EXPECT_TRUE(has(s1, p)) << p;
  }
  const TaskSpec hr3 = load_task("hook_reach_3", dir);
  EXPECT_EQ(hr3.objects.size(), 7u);
  EXPECT_TRUE(has(hr3.variants[0].initial_state, "on(yellow_box, rack)"));
  EXPECT_TRUE(has(hr3.variants[0].initial_state, "nonblocking(red_box, cyan_box)"));
  const TaskSpec cp1 = load_task("constrained_packing_1", dir);
  EXPECT_TRUE(has(cp1.variants[0].initial_state, "on(cyan_box, rack)"));
  EXPECT_EQ(cp1.variants[0].skeleton.size(), 4u);
  EXPECT_EQ(load_task("constrained_packing_2", dir).variants[0].skeleton.size(), 6u);
  EXPECT_EQ(load_task("constrained_packing_3", dir).variants[0].skeleton.size(), 8u);
  const TaskSpec rp1 = load_task("rearrangement_push_1", dir);
  EXPECT_EQ(strings(rp1.variants[0].skeleton).back(), "push(cyan_box, hook, rack)");
  EXPECT_TRUE(has(rp1.variants[0].initial_state, "nonblocking(rack, hook)"));
  EXPECT_TRUE(has(rp1.variants[0].initial_state, "beyondworkspace(rack)"));
  const TaskSpec rp3 = load_task("rearrangement_push_3", dir);
  EXPECT_EQ(rp3.variants[0].skeleton.size(), 8u);
  EXPECT_TRUE(has(rp3.variants[0].initial_state, "inoperationalzone(blue_box)"));
  EXPECT_TRUE(has(rp3.variants[0].initial_state, "infront(blue_box, rack)"));
}

TEST(TaskSpecFiles, TrainingDistributionsMatchTheReference) {
  const fs::path dir = source_tasks_dir();
  const TaskSpec place = load_task("train_place", dir);
  ASSERT_EQ(place.variants.size(), 4u);
  EXPECT_NEAR(place.variants[0].probability, 0.333 / 1.0, 1e-9);
  EXPECT_NEAR(place.variants[2].probability, 0.167, 1e-9);
  EXPECT_TRUE(has(place.variants[1].initial_state, "inhand(rack_box_1)"));
  EXPECT_TRUE(has(place.variants[3].initial_state, "handlegrasp(hook)"));
  const ObjectGroup* boxes = place.find_group("boxes");
  ASSERT_NE(boxes, nullptr);
  EXPECT_EQ(boxes->members.size(), 4u);
  EXPECT_EQ(boxes->nulls, 8);
  const ObjectSlot* hook = place.find_slot("hook");
  ASSERT_NE(hook, nullptr);
  EXPECT_EQ(hook->variants.size(), 2u);
  EXPECT_FALSE(hook->variants[1].has_value());
  const TaskSpec pick = load_task("train_pick", dir);
  EXPECT_NEAR(pick.variants[0].probability, 0.5, 1e-12);
  EXPECT_EQ(strings(pick.variants[1].skeleton), std::vector<std::string>{"pick(hook, table)"});
  EXPECT_EQ(load_task("train_pull", dir).find_group("boxes")->nulls, 7);
  const TaskSpec push = load_task("train_push", dir);
  EXPECT_TRUE(has(push.variants[1].initial_state, "upperhandlegrasp(hook)"));
  EXPECT_EQ(strings(push.variants[0].skeleton), std::vector<std::string>{"push(table_box_1, hook, rack)"});
}

TEST(TaskSpecParsing, FlowAndBlockListsBothWork) {
  const TaskSpec a = parse_task_spec(kGood);
  EXPECT_EQ(a.variants[0].initial_state.size(), 6u);
  EXPECT_TRUE(has(a.variants[0].initial_state, "nonblocking(blue_box, rack)"));
  EXPECT_EQ(a.variants[0].skeleton[1].to_string(), "pull(blue_box, hook)");
  EXPECT_EQ(a.variants[0].skeleton[1].call().skill, "pull");
  const TaskSpec b = parse_task_spec("name: demo\nobjects:\n  - table\n  - red_box\nskeleton:\n  - pick(red_box, table)\n"
                                     "initial_state:\n  - on(red_box, table)\n  - 'inworkspace(red_box)'\n");
  EXPECT_EQ(b.variants[0].initial_state.size(), 2u);
  EXPECT_FALSE(b.is_distribution());
}

TEST(TaskSpecParsing, BadPredicatesAndActionsAreNamed) {
  expect_error("name: t\nobjects: [table, red_box]\nskeleton: [pick(red_box, table)]\ninitial_state:\n"
               "  - on(red_box, table)\n  - onn(red_box, table)\n",
               {"bad.yaml:6:", "initial_state[1] 'onn(red_box, table)'", "unknown predicate 'onn'", "known: inworkspace"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton: [pick(red_box, table)]\ninitial_state:\n"
               "  - on(red_box)\n",
               {"bad.yaml:5:", "initial_state[0] 'on(red_box)'", "on takes 2 arguments, got 1"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton: [pick(red_box, table)]\ninitial_state:\n"
               "  - on(red_box, table)\n  - free(green_box)\n",
               {"bad.yaml:6:", "unknown object 'green_box'"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton:\n  - pick(red_box)\ninitial_state: [on(red_box, table)]\n",
               {"bad.yaml:4:", "skeleton[0] 'pick(red_box)'", "pick takes 2 arguments, got 1"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton:\n  - push(red_box, table, rack, hook)\n"
               "initial_state: [on(red_box, table)]\n",
               {"push takes 2 or 3 arguments, got 4"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton:\n  - grab(red_box, table)\ninitial_state: [on(red_box, table)]\n",
               {"unknown skill 'grab'"});
  expect_error("name: t\nobjects: [table, red_box, hook]\nskeleton:\n  - pull(red_box, table)\n"
               "initial_state: [on(red_box, table), on(hook, table)]\n",
               {"pull: argument 2 'table' must be a hook"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton:\n  - pick(blue_box, table)\ninitial_state: [on(red_box, table)]\n",
               {"skeleton[0] 'pick(blue_box, table)'", "unknown object 'blue_box'"});
  expect_error("name: t\nobjects: [table, red_box, hook]\nskeleton: [pick(red_box, table)]\n"
               "initial_state: [on(red_box, table), on(hook, table), infront(red_box, hook)]\n",
               {"infront: argument 2 'hook' must be a rack, it is a hook"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton: [pick(red_box, table)]\ninitial_state: [on(red_box, table), free(red_box, table)]\n",
               {"free takes 1 argument, got 2"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton: [pick(red_box, table)]\ninitial_state: ['on(red_box, table']\n",
               {"is not of the form name(arg, ...)"});
}

TEST(TaskSpecParsing, StructuralErrorsAreNamed) {
  expect_error("name: t\nobject: [table]\n", {"bad.yaml:2:", "unknown key 'object'"});
  expect_error("name: t\nobjects: [table, green_box]\nskeleton: [pick(green_box, table)]\n",
               {"objects[1]", "unknown object 'green_box'", "catalogue: table, rack"});
  expect_error("name: t\nobjects: [rack, red_box]\nskeleton: [pick(red_box, rack)]\n", {"exactly one table"});
  expect_error("name: t\nobjects: [table, red_box, red_box]\nskeleton: [pick(red_box, table)]\n",
               {"duplicate object name 'red_box'"});
  expect_error("name: t\nobjects: [table, red_box, blue_box]\nskeleton: [pick(red_box, table)]\ninitial_state: [on(red_box, table)]\n",
               {"object 'blue_box' has no placement", "on(blue_box, SUPPORT) or inhand(blue_box)"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton: [pick(red_box, table)]\n"
               "initial_state: [on(red_box, table), inworkspace(red_box), beyondworkspace(red_box)]\n",
               {"'red_box' is given two zones"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton: [pick(red_box, table)]\n"
               "initial_state: [on(red_box, table), inhand(red_box)]\n",
               {"'red_box' is placed twice"});
  expect_error("name: t\nobjects: [table, hook]\nskeleton: [place(hook, table)]\ninitial_state: [on(hook, table), handlegrasp(hook)]\n",
               {"a grasp mode needs inhand(hook)"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton: []\n", {"skeleton", "non-empty list"});
  expect_error("name: t\nobjects: [table, red_box]\ninitial_state: [on(red_box, table)]\n", {"missing 'skeleton'"});
  expect_error("name: t\nobjects: [table, red_box]\nskeleton: [pick(red_box, table)\n", {"bad.yaml:", "YAML syntax error: end of sequence flow not found"});
  expect_error("name: t\nobjects:\n  - table\n  - {name: a, group: boxes}\nskeleton: [pick(a, table)]\ninitial_state: [on(a, table)]\n",
               {"bad.yaml:4:", "unknown group 'boxes'"});
  expect_error("name: t\ngroups:\n  boxes: {members: [red_box, blue_box], nulls: 0}\nobjects:\n  - table\n"
               "  - {name: a, group: boxes}\n  - {name: b, group: boxes}\n  - {name: c, group: boxes}\n"
               "skeleton: [pick(a, table)]\ninitial_state: [on(a, table), on(b, table), on(c, table)]\n",
               {"3 slots draw from this group but it has only 2 members and 0 nulls"});
  expect_error("name: t\nobjects: [table, red_box]\nvariants:\n  - probability: 0.5\n    skeleton: [pick(red_box, table)]\n"
               "    initial_state: [on(red_box, table)]\n  - skeleton: [pick(red_box, table)]\n"
               "    initial_state: [on(red_box, table)]\n",
               {"give a probability for every variant or for none"});
  expect_error("name: t\nobjects: [table, red_box]\nvariants:\n  - probability: -1\n    skeleton: [pick(red_box, table)]\n"
               "    initial_state: [on(red_box, table)]\n",
               {"bad.yaml:4:", "variants[0].probability", "must be a positive number"});
  expect_error("name: t\nobjects: [table, rack, hook, red_box, blue_box, yellow_box, cyan_box, {name: b2, variants: [red_box]}]\n"
               "skeleton: [pick(red_box, table)]\n",
               {"up to 8 objects can be present at once"});
}

TEST(TaskSpecParsing, OptionalSlotsNeedARealEntryForSkills) {
  expect_error("name: t\nobjects: [table, {name: h, variants: [null]}]\nskeleton: [pick(h, table)]\n",
               {"needs at least one real object"});
  const TaskSpec ok = parse_task_spec(
      "name: t\nobjects: [table, red_box, {name: h, variants: [hook, null]}]\nskeleton: [pick(red_box, table)]\n"
      "initial_state: [on(red_box, table), on(h, table)]\n");
  EXPECT_TRUE(ok.is_distribution());
  EXPECT_EQ(ok.find_slot("h")->kind, ObjectKind::kHook);
}

class TasksDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("stap_tasks_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "demo.yaml") << kGood;
    std::ofstream(dir_ / "misnamed.yaml") << kGood;
    unsetenv("STAP_TASKS_DIR");
  }
  void TearDown() override {
    unsetenv("STAP_TASKS_DIR");
    fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(TasksDirectory, ExplicitDirectoryEnvironmentAndFallback) {
  EXPECT_EQ(list_tasks(dir_), (std::vector<std::string>{"demo", "misnamed"}));
  EXPECT_EQ(load_task("demo", dir_).name, "demo");
  setenv("STAP_TASKS_DIR", dir_.c_str(), 1);
  EXPECT_EQ(resolve_tasks_dir(), dir_);
  EXPECT_EQ(load_task("demo").name, "demo");
  setenv("STAP_TASKS_DIR", (dir_ / "nope").c_str(), 1);
  EXPECT_THROW(resolve_tasks_dir(), NotFoundError);
  unsetenv("STAP_TASKS_DIR");
  // Without an explicit directory or the variable: the installed directory if there is one, else the fallback.
  const fs::path resolved = resolve_tasks_dir({}, dir_);
  EXPECT_TRUE(resolved == dir_ || resolved == installed_tasks_dir());
  EXPECT_THROW(resolve_tasks_dir(dir_ / "nope"), NotFoundError);
  // A path to a file loads it directly.
  EXPECT_EQ(load_task((dir_ / "demo.yaml").string()).name, "demo");
}

TEST_F(TasksDirectory, UnknownAndMisnamedTasks) {
  try {
    load_task("hook_reach_9", dir_);
    FAIL() << "no error";
  } catch (const NotFoundError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no task 'hook_reach_9'"), std::string::npos) << m;
    EXPECT_NE(m.find("available: demo, misnamed"), std::string::npos) << m;
  }
  try {
    load_task("misnamed", dir_);
    FAIL() << "no error";
  } catch (const TaskSpecError& e) {
    EXPECT_NE(std::string(e.what()).find("name 'demo' does not match the file name 'misnamed.yaml'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(load_task_spec(dir_ / "absent.yaml"), NotFoundError);
}

TEST(TaskCatalogue, ObjectsAndKinds) {
  EXPECT_EQ(catalogue_names().size(), 7u);
  EXPECT_EQ(catalogue_kind("rack"), ObjectKind::kRack);
  EXPECT_FALSE(catalogue_kind("green_box").has_value());
  const SceneObject o = make_catalogue_object("red_box", "table_box_1");
  EXPECT_EQ(o.name, "table_box_1");
  EXPECT_EQ(o.kind, ObjectKind::kBox);
  EXPECT_NEAR(o.state.box_size.z(), 0.118, 1e-12);
  EXPECT_THROW(make_catalogue_object("green_box", "x"), NotFoundError);
}

}  // namespace
}  // namespace stap::sim
