// The stap_symbolic command: outputs and exit codes (0 found, 1 none, 2 bad input).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "test_data.hpp"

namespace {

using stap::symbolic::testing::data;

struct CliResult {
  int status = -1;
  std::string out;  // stdout and stderr together
};

CliResult run(const std::string& args) {
  CliResult r;
  std::string command = std::string(STAP_SYMBOLIC_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

std::string hook() { return "--domain " + data("hook_reach/domain.pddl") + " --problem " + data("hook_reach/p01.pddl"); }

std::string temp_file(const std::string& name, const std::string& text) {
  auto path = std::filesystem::temp_directory_path() / ("stap_symbolic_cli_" + std::to_string(getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(Cli, EnumeratePrintsNumberedSkeletons) {
  CliResult r = run("enumerate " + hook());
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.substr(0, r.out.find(";")),
            "skeleton 1 (1 actions):\n  pick(red_box, table)\n"
            "skeleton 2 (4 actions):\n  pick(hook, table)\n  pull(red_box, hook)\n  place(hook, table)\n  pick(red_box, table)\n");
  EXPECT_NE(r.out.find("; 2 skeleton(s) of at most 4 actions (exhausted)"), std::string::npos) << r.out;
}

TEST(Cli, EnumerateWithNothingWithinTheDepthExitsOne) {
  CliResult r = run("enumerate " + hook() + " --max-depth 0");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("; 0 skeleton(s)"), std::string::npos) << r.out;
}

TEST(Cli, PlanAndValidateRoundTrip) {
  CliResult blind = run("plan --search blind --domain " + data("hook_reach/domain.pddl") + " --problem " + data("hook_reach/p02.pddl"));
  ASSERT_EQ(blind.status, 0) << blind.out;
  EXPECT_EQ(blind.out.substr(0, blind.out.find(";")),
            "pick(blue_box, red_box)\npull(red_box, blue_box)\nplace(blue_box, table)\npick(red_box, table)\n");
  EXPECT_NE(blind.out.find("; 4 actions, optimal (blind A*)"), std::string::npos) << blind.out;
  CliResult hadd = run("plan --search hadd " + hook());
  EXPECT_EQ(hadd.status, 0) << hadd.out;
  std::string plan = temp_file("plan.txt", blind.out);
  CliResult valid = run("validate --domain " + data("hook_reach/domain.pddl") + " --problem " + data("hook_reach/p02.pddl") + " --plan " + plan);
  EXPECT_EQ(valid.status, 0) << valid.out;
  EXPECT_EQ(valid.out, "valid: 4 step(s) reach the goal\n");
  std::string bad = temp_file("bad.txt", "pick(hook, table)\npick(red_box, table)\n");
  CliResult invalid = run("validate " + hook() + " --plan " + bad);
  EXPECT_EQ(invalid.status, 1);
  EXPECT_EQ(invalid.out, "invalid: step 2 pick(red_box, table): precondition (not (inhand hook)) is false\n");
  std::filesystem::remove(plan);
  std::filesystem::remove(bad);
}

TEST(Cli, UnsolvableExitsOne) {
  std::string problem = temp_file("unsolvable.pddl",
                                  "(define (problem u) (:domain hook_reach) (:objects b - box) (:goal (on table b)))");
  CliResult r = run("plan --domain " + data("hook_reach/domain.pddl") + " --problem " + problem);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("; no plan (blind A*, unsolvable)"), std::string::npos) << r.out;
  std::filesystem::remove(problem);
}

TEST(Cli, BadInputExitsTwo) {
  std::string broken = temp_file("broken.pddl", "(define (problem u) (:domain hook_reach)\n  (:goal (inhand nothing)))");
  CliResult r = run("plan --domain " + data("hook_reach/domain.pddl") + " --problem " + broken);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "stap_symbolic: " + broken + ":2:18: unknown object 'nothing'\n");
  std::filesystem::remove(broken);
  EXPECT_EQ(run("plan " + hook() + " --search dijkstra").status, 2);
  EXPECT_EQ(run("plan --problem " + data("hook_reach/p01.pddl")).status, 2);
  EXPECT_EQ(run("enumerate " + hook() + " --max-depth -1").status, 2);
  EXPECT_EQ(run("enumerate " + hook() + " --frobnicate").status, 2);
  EXPECT_EQ(run("validate " + hook() + " --plan /nonexistent/plan.txt").status, 2);
  EXPECT_EQ(run("").status, 2);
}

TEST(Cli, HelpShowsDefaultsAndVersion) {
  CliResult help = run("enumerate --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--max-depth"), std::string::npos);
  EXPECT_NE(help.out.find("4"), std::string::npos) << help.out;
  CliResult version = run("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("stap_symbolic ", 0), 0u) << version.out;
}

}  // namespace
