// stap_load: many clients of one executive or one skill_server at once. Checks that every request gets exactly
// one reply (a result, or UNAVAILABLE because the server's queue is full), and reports latency, throughput and
// the resident memory of the processes given with --pid.
//
//   stap_load solve [--clients N] [--concurrent M] [--requests K] [--execute] [--task T] [--pid NAME=PID]...
//   stap_load rollout [--clients N] [--concurrent M] [--requests K] [--batch B] [--pid NAME=PID]...
//
// Exit status: 0 when every request got exactly one expected reply, 1 otherwise, 2 bad usage.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "load_run.hpp"
#include "stap_cli/cli.hpp"
#include "stap_cli/this_build.hpp"

namespace {

using stap_load::LoadResult;

struct Cli {
  stap_load::LoadOptions load;
  std::vector<std::string> pids;
  std::vector<std::string> rss_after{"100"};
  std::string label;
  std::string json;
  stap_load::SolveLoad solve;
  stap_load::RolloutLoad rollout;
  int batch = 8;
};

void parse_pids(Cli& cli) {
  for (const std::string& p : cli.pids) {
    const auto eq = p.find('=');
    int pid = 0;
    try {
      if (eq == std::string::npos || eq == 0) throw std::invalid_argument(p);
      std::size_t used = 0;
      pid = std::stoi(p.substr(eq + 1), &used);
      if (used != p.size() - eq - 1 || pid <= 0) throw std::invalid_argument(p);
    } catch (const std::logic_error&) {
      throw stap::cli::UsageError("--pid takes NAME=PID with a positive PID, not '" + p + "'");
    }
    cli.load.pids[p.substr(0, eq)] = pid;
  }
  cli.load.rss_after.clear();
  for (const std::string& n : cli.rss_after) {
    try {
      std::size_t used = 0;
      const unsigned long long v = std::stoull(n, &used);
      if (used != n.size() || v == 0) throw std::invalid_argument(n);
      cli.load.rss_after.push_back(v);
    } catch (const std::logic_error&) {
      throw stap::cli::UsageError("--rss-after takes positive request counts, not '" + n + "'");
    }
  }
}

double quantile_or_zero(const std::vector<double>& v, double q) { return v.empty() ? 0 : stap_load::quantile(v, q); }

// Prints the summary, one machine-readable "row:" line, and the JSON file; returns the exit status.
int report(const Cli& cli, const LoadResult& r) {
  const stap_load::Tally& t = r.tally;
  std::vector<double> all, results, refusals;
  std::size_t executed = 0, task_success = 0;
  for (const stap_load::Outcome& o : t.outcomes) {
    executed += o.executed;
    task_success += o.task_success;
    all.push_back(o.latency_s);
    (o.status == "STATUS_OK" ? results : refusals).push_back(o.latency_s);
  }
  const bool ok = t.exactly_one_reply_each();
  std::printf("%s: %llu requests, %zu replies, %llu unexpected: %s\n", cli.label.c_str(),
              static_cast<unsigned long long>(t.sent), t.outcomes.size(), static_cast<unsigned long long>(t.unexpected()),
              ok ? "exactly one reply each" : "FAILED: not exactly one expected reply per request");
  for (const auto& [status, n] : t.by_status()) std::printf("  %-34s %llu\n", status.c_str(), static_cast<unsigned long long>(n));
  if (executed > 0) std::printf("  executed on the simulator: %zu, task success: %zu\n", executed, task_success);
  std::printf("  latency all: median %.3f s, p99 %.3f s; results: median %.3f s, p99 %.3f s\n",
              quantile_or_zero(all, 0.5), quantile_or_zero(all, 0.99), quantile_or_zero(results, 0.5),
              quantile_or_zero(results, 0.99));
  std::printf("  throughput: %.2f replies/s, %.2f results/s over %.1f s\n", t.outcomes.size() / r.wall_s,
              results.size() / r.wall_s, r.wall_s);
  nlohmann::json memory = nlohmann::json::array();
  for (const stap_load::MemorySample& m : r.memory) {
    std::printf("  VmRSS after %llu requests:", static_cast<unsigned long long>(m.after_requests));
    for (const auto& [name, kib] : m.resident_kib) std::printf(" %s %.1f MiB", name.c_str(), kib / 1024.0);
    std::printf("\n");
    memory.push_back({{"after_requests", m.after_requests}, {"resident_kib", m.resident_kib}});
  }
  std::printf("row: %s %llu %zu %zu %zu %llu %.3f %.3f %.3f %.3f %.2f %.2f\n", cli.label.c_str(),
              static_cast<unsigned long long>(t.sent), t.outcomes.size(), results.size(), refusals.size(),
              static_cast<unsigned long long>(t.unexpected()), quantile_or_zero(all, 0.5),
              quantile_or_zero(all, 0.99), quantile_or_zero(results, 0.5), quantile_or_zero(results, 0.99),
              t.outcomes.size() / r.wall_s, results.size() / r.wall_s);
  if (!cli.json.empty()) {
    nlohmann::json j = {{"label", cli.label},
                        {"clients", cli.load.clients},
                        {"concurrent", cli.load.concurrent},
                        {"sent", t.sent},
                        {"replies", t.outcomes.size()},
                        {"results", results.size()},
                        {"refusals", refusals.size()},
                        {"executed", executed},
                        {"task_success", task_success},
                        {"unexpected", t.unexpected()},
                        {"by_status", t.by_status()},
                        {"exactly_one_reply_each", ok},
                        {"latency_s", {{"median", quantile_or_zero(all, 0.5)}, {"p99", quantile_or_zero(all, 0.99)}}},
                        {"result_latency_s",
                         {{"median", quantile_or_zero(results, 0.5)}, {"p99", quantile_or_zero(results, 0.99)}}},
                        {"wall_s", r.wall_s},
                        {"replies_per_s", t.outcomes.size() / r.wall_s},
                        {"memory", memory}};
    std::ofstream(cli.json) << j.dump(2) << "\n";
  }
  return ok ? stap::cli::kExitSuccess : stap::cli::kExitFailure;
}

void common_options(stap::cli::Command& c, Cli& cli, int concurrent) {
  cli.load.concurrent = concurrent;
  c.option("--clients", cli.load.clients, "clients, each a DDS participant of its own").range(1, 64);
  c.option("--concurrent", cli.load.concurrent, "calls in flight per client").range(1, 64);
  c.option("--requests", cli.load.requests, "requests in all; 0: clients x concurrent");
  c.option("--timeout", cli.load.timeout_s, "per call, seconds (a reply waits behind the server's queue)").range(1, 7200);
  c.option("--pid", cli.pids, "NAME=PID: a process whose VmRSS is sampled (repeatable)");
  c.option("--rss-after", cli.rss_after, "completed-request counts at which memory is sampled (also at the end)")
      .delimiter(',');
  c.option("--json", cli.json, "also write the figures to this JSON file").value_name("FILE");
  c.domain(cli.load.domain_id);
}

}  // namespace

int main(int argc, char** argv) {
  stap::cli::Program program("stap_load", "Load on the planning graph: exactly one reply per request, latency, memory.",
                             STAP_THIS_BUILD);
  Cli solve_cli, rollout_cli;
  solve_cli.label = "solve";
  rollout_cli.label = "rollout";
  solve_cli.load.clients = 10;
  rollout_cli.load.clients = 4;
  auto& solve = program.subcommand("solve", "concurrent <executive>/solve calls (plan only unless --execute)");
  common_options(solve, solve_cli, 10);
  solve.option("--executive", solve_cli.solve.executive, "the executive's name");
  solve.option("--task", solve_cli.solve.task, "the task every solve resets to (the seed is the request's index)");
  solve.flag("--execute", solve_cli.solve.execute, "execute the plans on sim_server (closed loop)");
  solve.option("--label", solve_cli.label, "the name of this run in the output");
  solve.action([&] {
    parse_pids(solve_cli);
    return report(solve_cli, stap_load::run_solves(solve_cli.load, solve_cli.solve));
  });
  auto& rollout = program.subcommand("rollout", "concurrent <skills>/rollout calls on <sim>/reset's scene of --task");
  rollout_cli.load.requests = 1000;
  common_options(rollout, rollout_cli, 1);
  rollout.option("--skills", rollout_cli.rollout.skills, "the skill_server's name");
  rollout.option("--sim", rollout_cli.rollout.sim, "the sim_server whose reset gives the initial world");
  rollout.option("--task", rollout_cli.rollout.task, "the task whose scene is rolled out (skeleton pick(hook, table))");
  rollout.option("--batch", rollout_cli.batch, "samples per rollout").range(1, 4096);
  rollout.option("--label", rollout_cli.label, "the name of this run in the output");
  rollout.action([&] {
    parse_pids(rollout_cli);
    rollout_cli.rollout.batch = static_cast<std::uint32_t>(rollout_cli.batch);
    return report(rollout_cli, stap_load::run_rollouts(rollout_cli.load, rollout_cli.rollout));
  });
  return program.run(argc, argv);
}
