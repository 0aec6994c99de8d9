// The conventions of stap_cli: --help and --version exit 0, bad usage exits 2 naming the option, body errors
// map to 1 or 2, the shared options parse and check their ranges, seed ranges.

#include <gtest/gtest.h>

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "stap_cli/cli.hpp"
#include "stap_cli/this_build.hpp"
#include "stap_core/errors.hpp"

namespace stap::cli {
namespace {

// Captures std::cout and std::cerr while alive.
class Capture {
 public:
  Capture() : out_(std::cout.rdbuf(out.rdbuf())), err_(std::cerr.rdbuf(err.rdbuf())) {}
  ~Capture() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  std::ostringstream out, err;

 private:
  std::streambuf* out_;
  std::streambuf* err_;
};

struct Options {
  std::string task = "hook_reach_1";
  std::uint64_t seed = 7;
  SeedRange seeds{0, 100};
  int domain = 0;
  int threads = 2;
  double sigma = 0.3;
  bool quiet = false;
  std::string method = "policy_cem";
};

// A program "tool" with a subcommand "run" whose body records that it ran.
struct Tool {
  Program program{"tool", "A test tool.", BuildInfo{"abc123", "Release"}};
  Options o;
  int ran = 0;
  std::function<int()> body = [] { return 0; };

  Tool() {
    program.domain(o.domain);
    Command& run = program.subcommand("run", "run a task");
    run.option("--task", o.task, "task name");
    run.seed(o.seed, "scene seed");
    run.seeds(o.seeds, "scene seeds");
    run.threads(o.threads, "worker threads");
    run.option("--sigma", o.sigma, "initial standard deviation").range(0, 1);
    run.option("--method", o.method, "planner").choices({"policy_cem", "greedy"});
    run.quiet(o.quiet);
    run.action([this] {
      ++ran;
      return body();
    });
  }
};

TEST(Cli, HelpListsEveryOptionWithDefaultsAndRanges) {
  Tool tool;
  Capture capture;
  EXPECT_EQ(tool.program.run({"run", "--help"}), 0);
  const std::string help = capture.out.str();
  for (const char* expected : {"--task", "hook_reach_1", "--seed", "=7", "--seeds", "0:100", "--threads",
                               "[1, 256]", "--sigma", "[0, 1]", "policy_cem", "greedy", "--quiet"}) {
    EXPECT_NE(help.find(expected), std::string::npos) << expected << " missing in:\n" << help;
  }
  EXPECT_EQ(tool.ran, 0);
}

TEST(Cli, RootHelpListsSubcommandsAndSharedOptions) {
  Tool tool;
  Capture capture;
  EXPECT_EQ(tool.program.run({"--help"}), 0);
  EXPECT_NE(capture.out.str().find("run"), std::string::npos);
  EXPECT_NE(capture.out.str().find("--domain"), std::string::npos);
  EXPECT_NE(capture.out.str().find("[0, 232]"), std::string::npos);
  EXPECT_NE(capture.out.str().find("STAP_DOMAIN_ID"), std::string::npos);
}

TEST(Cli, VersionPrintsRevisionAndBuildType) {
  Tool tool;
  Capture capture;
  EXPECT_EQ(tool.program.run({"--version"}), 0);
  EXPECT_EQ(capture.out.str(), "tool abc123 (Release)\n");
}

TEST(Cli, ThisBuildIsTheGeneratedRevision) {
  const BuildInfo build = STAP_THIS_BUILD;
  const std::string revision = build.git_revision;
  // A 40-digit commit (with "-dirty" for local changes), or "unknown" outside a git checkout.
  EXPECT_TRUE(revision == "unknown" || revision.size() >= 40) << revision;
  EXPECT_FALSE(std::string(build.build_type).empty());
}

TEST(Cli, UnknownOptionExits2NamingIt) {
  Tool tool;
  Capture capture;
  EXPECT_EQ(tool.program.run({"run", "--bogus"}), 2);
  EXPECT_NE(capture.err.str().find("--bogus"), std::string::npos) << capture.err.str();
  EXPECT_NE(capture.err.str().find("tool run"), std::string::npos) << capture.err.str();
  EXPECT_EQ(tool.ran, 0);
}

TEST(Cli, AnUnknownOptionIsNamedBeforeAMissingRequiredOne) {
  Program program("tool", "A test tool.", BuildInfo{});
  std::string task;
  program.option("--task", task, "task").required();
  program.action([] { return 0; });
  Capture capture;
  EXPECT_EQ(program.run({"--tsk", "hook_reach_1"}), 2);
  EXPECT_NE(capture.err.str().find("--tsk"), std::string::npos) << capture.err.str();
}

TEST(Cli, MalformedAndOutOfRangeValuesExit2NamingTheOption) {
  const std::vector<std::vector<std::string>> bad{
      {"run", "--seed", "abc"},    {"run", "--seed", "-1"},       {"run", "--threads", "0"},
      {"run", "--sigma", "2"},     {"run", "--sigma", "x"},       {"run", "--seeds", "5:2"},
      {"run", "--seeds", "a:b"},   {"run", "--method", "oracle"}, {"--domain", "300", "run"},
      {"run", "--seed"},           {"run", "extra_positional"},   {"nonsense"}};
  for (const auto& args : bad) {
    Tool tool;
    Capture capture;
    EXPECT_EQ(tool.program.run(args), 2) << args.back();
    const std::string& name = args.size() > 1 && args[1].rfind("--", 0) == 0 ? args[1] : args[0];
    EXPECT_NE(capture.err.str().find(name), std::string::npos) << "'" << name << "' not in: " << capture.err.str();
    EXPECT_EQ(tool.ran, 0);
  }
}

TEST(Cli, ValuesReachTheOptionsStruct) {
  Tool tool;
  EXPECT_EQ(tool.program.run({"run", "--task", "t", "--seed", "12", "--seeds", "3:9", "--threads", "4", "--sigma",
                              "0.5", "--method", "greedy", "--quiet", "--domain", "17"}),
            0);
  EXPECT_EQ(tool.ran, 1);
  EXPECT_EQ(tool.o.task, "t");
  EXPECT_EQ(tool.o.seed, 12u);
  EXPECT_EQ(tool.o.seeds.first, 3u);
  EXPECT_EQ(tool.o.seeds.last, 9u);
  EXPECT_EQ(tool.o.threads, 4);
  EXPECT_DOUBLE_EQ(tool.o.sigma, 0.5);
  EXPECT_EQ(tool.o.method, "greedy");
  EXPECT_TRUE(tool.o.quiet);
  EXPECT_EQ(tool.o.domain, 17);  // a parent's option after the subcommand's name
}

TEST(Cli, ListsSplitAtTheDelimiterAndTheCommandLineIsRecorded) {
  Program program("tool", "A test tool.", BuildInfo{});
  std::vector<std::string> methods{"policy_cem"};
  program.option("--methods", methods, "methods").delimiter(',').choices({"policy_cem", "greedy", "oracle"});
  program.action([] { return 0; });
  EXPECT_EQ(program.run({"--methods", "greedy,oracle"}), 0);
  EXPECT_EQ(methods, (std::vector<std::string>{"greedy", "oracle"}));
  EXPECT_EQ(program.command_line(), "tool --methods greedy,oracle");
  Capture capture;
  EXPECT_EQ(program.run({"--methods", "greedy,teleport"}), 2);
  EXPECT_NE(capture.err.str().find("teleport"), std::string::npos) << capture.err.str();
}

TEST(Cli, PassThroughKeepsPrefixedArgumentsAndRefusesOthers) {
  Program program("bench", "A benchmark.", BuildInfo{});
  int queries = 200;
  std::vector<std::string> passed;
  program.option("--queries", queries, "queries").range(1, 100000);
  program.pass_through("--benchmark_", &passed);
  program.action([] { return 0; });
  EXPECT_EQ(program.run({"--benchmark_filter=Transit", "--queries=20", "--benchmark_out=x.json"}), 0);
  EXPECT_EQ(queries, 20);
  EXPECT_EQ(passed, (std::vector<std::string>{"--benchmark_filter=Transit", "--benchmark_out=x.json"}));
  Capture capture;
  EXPECT_EQ(program.run({"--benchmark_filter=Transit", "--bogus"}), 2);
  EXPECT_NE(capture.err.str().find("--bogus"), std::string::npos) << capture.err.str();
}

TEST(Cli, ARepeatedOptionTakesItsLastValue) {
  Tool tool;
  EXPECT_EQ(tool.program.run({"run", "--seed", "3", "--task", "a", "--seed", "5"}), 0);
  EXPECT_EQ(tool.o.seed, 5u);
  Program program("tool", "A test tool.", BuildInfo{});
  std::vector<std::string> tasks;
  program.option("--task", tasks, "tasks");
  program.action([] { return 0; });
  EXPECT_EQ(program.run({"--task", "a", "--task", "b"}), 0);
  EXPECT_EQ(tasks, (std::vector<std::string>{"a", "b"}));
}

TEST(Cli, DomainDefaultsToTheEnvironment) {
  setenv("STAP_DOMAIN_ID", "42", 1);
  Tool tool;
  EXPECT_EQ(tool.program.run({"run"}), 0);
  EXPECT_EQ(tool.o.domain, 42);
  setenv("STAP_DOMAIN_ID", "999", 1);
  Tool out_of_range;
  Capture capture;
  EXPECT_EQ(out_of_range.program.run({"run"}), 2);
  EXPECT_NE(capture.err.str().find("--domain"), std::string::npos) << capture.err.str();
  unsetenv("STAP_DOMAIN_ID");
}

TEST(Cli, MissingSubcommandExits2) {
  Tool tool;
  Capture capture;
  EXPECT_EQ(tool.program.run({}), 2);
  EXPECT_NE(capture.err.str().find("a command is required (run)"), std::string::npos) << capture.err.str();
}

TEST(Cli, BodyErrorsMapToExitStatuses) {
  Tool tool;
  Capture capture;
  tool.body = [] () -> int { throw UsageError("give --task or --all"); };
  EXPECT_EQ(tool.program.run({"run"}), 2);
  EXPECT_NE(capture.err.str().find("tool run: give --task or --all"), std::string::npos) << capture.err.str();
  Tool config;
  config.body = [] () -> int { throw ConfigError("sim.time_step", "must be positive"); };
  EXPECT_EQ(config.program.run({"run"}), 2);
  Tool failing;
  failing.body = [] () -> int { throw std::runtime_error("disk full"); };
  EXPECT_EQ(failing.program.run({"run"}), 1);
  EXPECT_NE(capture.err.str().find("tool run: disk full"), std::string::npos);
  Tool status;
  status.body = [] { return 1; };
  EXPECT_EQ(status.program.run({"run"}), 1);
}

TEST(Cli, ParamsMustExist) {
  Program program("tool", "A test tool.", BuildInfo{});
  std::string params;
  program.params(params);
  program.action([] { return 0; });
  Capture capture;
  EXPECT_EQ(program.run({"--params", "/no/such/file.yaml"}), 2);
  EXPECT_NE(capture.err.str().find("--params"), std::string::npos);
}

TEST(SeedRange, Parses) {
  EXPECT_EQ(parse_seed_range("0:5").first, 0u);
  EXPECT_EQ(parse_seed_range("0:5").size(), 5u);
  EXPECT_EQ(parse_seed_range("7").first, 7u);
  EXPECT_EQ(parse_seed_range("7").size(), 1u);
  EXPECT_EQ(to_string(parse_seed_range("3:9")), "3:9");
  EXPECT_EQ(to_string(parse_seed_range("3")), "3");
  for (const char* bad : {"", ":", "5:2", "5:5", "a:3", "1:b", "-1:3", "1:2:3", "1.5"}) {
    EXPECT_THROW(parse_seed_range(bad), UsageError) << bad;
  }
}

}  // namespace
}  // namespace stap::cli
