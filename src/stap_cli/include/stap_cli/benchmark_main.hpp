#pragma once

// For Google Benchmark programs with options of their own: the Program parses those and passes the
// --benchmark_* arguments through (Command::pass_through), then its action runs the benchmarks:
//
//   std::vector<std::string> benchmark_arguments;
//   program.pass_through("--benchmark_", &benchmark_arguments);
//   program.action([&] { return stap::cli::run_benchmarks(argv[0], benchmark_arguments); });
//
// Header-only, so that stap_cli itself does not link Google Benchmark (the benchmark targets do).

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace stap::cli {

/// Runs every registered benchmark with `arguments` as Google Benchmark's command line; returns 0.
inline int run_benchmarks(const char* program, std::vector<std::string> arguments) {
  std::vector<char*> argv{const_cast<char*>(program)};
  for (std::string& a : arguments) argv.push_back(a.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace stap::cli
