#pragma once

// The two loads stap_load generates. Each client is a participant of its own (a separate program as the server
// sees it: its own client id and reply reader) with `concurrent` threads calling at once through one
// ServiceClient.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "stap_load/load_stats.hpp"

namespace stap_load {

struct LoadOptions {
  int clients = 10;
  int concurrent = 10;          ///< calls in flight per client
  std::uint64_t requests = 0;   ///< in all; 0 = clients * concurrent (one call per thread)
  double timeout_s = 600;       ///< per call: long enough to wait behind a full queue
  std::map<std::string, int> pids;           ///< component name -> process whose VmRSS is sampled
  std::vector<std::uint64_t> rss_after{100};  ///< completed-request counts at which memory is sampled (and at the end)
  int domain_id = -1;
};

struct SolveLoad {
  std::string executive = "executive";
  std::string task = "hook_reach_1";
  bool execute = false;
};

struct RolloutLoad {
  std::string skills = "skills";
  std::string sim = "sim";    ///< the initial world comes from <sim>/reset once, before the load
  std::string task = "hook_reach_1";
  std::uint32_t batch = 8;
};

/// Memory of every given process at a completed-request count.
struct MemorySample {
  std::uint64_t after_requests = 0;
  std::map<std::string, std::int64_t> resident_kib;
};

struct LoadResult {
  Tally tally;
  double wall_s = 0;
  std::vector<MemorySample> memory;
};

LoadResult run_solves(const LoadOptions& options, const SolveLoad& load);
LoadResult run_rollouts(const LoadOptions& options, const RolloutLoad& load);

}  // namespace stap_load
