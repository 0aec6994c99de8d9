#pragma once

// The subcommands of `stap_data` (stap_data_main.cpp): generate and summarise labelled-execution datasets.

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

/// `stap_data generate PRIMITIVE`: the shards not yet complete, over worker processes, then the summary.
int data_generate(const DataGenerateOptions& options);
/// `stap_data summary PRIMITIVE`: per call type counts, success rates and failure reasons of the shards.
int data_summary(const DataSummaryOptions& options);

}  // namespace stap::apps
