#pragma once

// The subcommands of `stap_data` (stap_data_main.cpp): generate and summarise labelled-execution datasets, and
// measure skills on held-out episodes.

#include <cstdint>
#include <string>
#include <vector>

#include "stap_cli/cli.hpp"

namespace stap::apps {

struct DataGenerateOptions {
  std::string primitive;
  std::string out = "out/data";
  stap::cli::SeedRange shards{0, 4};
  int shard_size = 50000;
  double max_failure_fraction = 0.6;
  std::uint64_t seed = 0;
  int workers = 2;
  std::string config;
  std::vector<std::string> set;
  bool quiet = false;
};

struct DataSummaryOptions {
  std::string primitive;
  std::string data = "out/data";
  bool verify = false;
};

struct DataEvaluateOptions {
  std::string primitive;
  std::vector<std::string> libraries;  ///< NAME=DIR
  std::string distribution = "dataset";
  int episodes = 1000;
  int search_actions = 100;
  double planner_noise = 0.3;
  std::uint64_t seed = 20261216;
  int workers = 2;
  std::string out = "out/skill_evaluation";
  bool quiet = false;
};

struct DataEvaluationReportOptions {
  std::string directory;
  std::string command;  ///< the command the table names as its source
};

/// `stap_data generate PRIMITIVE`: the shards not yet complete, over worker processes, then the summary.
int data_generate(const DataGenerateOptions& options);
/// `stap_data summary PRIMITIVE`: per call type counts, success rates and failure reasons of the shards.
int data_summary(const DataSummaryOptions& options);
/// `stap_data evaluate PRIMITIVE`: libraries on the same held-out episodes, success overall and on the feasible
/// subset, and their critics' calibration (stap_data_evaluate.cpp).
int data_evaluate(const DataEvaluateOptions& options);
/// `stap_data evaluation-report DIR`: DIR/skills.md, a table of every `stap_data evaluate` result in DIR.
int data_evaluation_report(const DataEvaluationReportOptions& options);

}  // namespace stap::apps
