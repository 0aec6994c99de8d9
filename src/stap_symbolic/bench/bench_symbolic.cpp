// Parse + ground + enumerate for problems of the reference's TAMP size (launch_scripts/bench.sh symbolic).
// Target: the whole pipeline of a TAMP problem (max depth 4) within 10 ms.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "stap_symbolic/enumerator.hpp"
#include "stap_symbolic/parser.hpp"
#include "stap_symbolic/search.hpp"

namespace {

using namespace stap::symbolic;

std::string read(const std::string& relative) {
  std::ifstream in(std::string(STAP_SYMBOLIC_DATA) + "/" + relative);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Files {
  std::string domain, problem;
};

Files files(const std::string& domain, const std::string& problem) {
  return {read(domain + "/domain.pddl"), read(domain + "/" + problem + ".pddl")};
}

/// Everything the task planner does for one TAMP problem: parse, ground, enumerate every skeleton.
void pipeline(benchmark::State& state, const Files& f) {
  std::size_t skeletons = 0, nodes = 0;
  for (auto _ : state) {
    Domain d = parse_domain(f.domain);
    GroundTask t = ground(d, parse_problem(f.problem, d));
    SkeletonEnumerator e(t);
    std::vector<int> s;
    skeletons = 0;
    while (e.next(s) == EnumerationStatus::Found) ++skeletons;
    nodes = e.generated();
    benchmark::DoNotOptimize(skeletons);
  }
  state.counters["skeletons"] = static_cast<double>(skeletons);
  state.counters["nodes"] = static_cast<double>(nodes);
}

void BM_HookReachTamp(benchmark::State& state) { pipeline(state, files("hook_reach", "p01")); }
void BM_HookReachStacked(benchmark::State& state) { pipeline(state, files("hook_reach", "p02")); }
void BM_ConstrainedPackingTamp(benchmark::State& state) { pipeline(state, files("constrained_packing", "p01")); }

void BM_ParseAndGround(benchmark::State& state) {
  Files f = files("constrained_packing", "p01");
  for (auto _ : state) {
    Domain d = parse_domain(f.domain);
    GroundTask t = ground(d, parse_problem(f.problem, d));
    benchmark::DoNotOptimize(t.actions.size());
  }
}

void search(benchmark::State& state, Heuristic h) {
  Files f = files("logistics", "p02");
  Domain d = parse_domain(f.domain);
  GroundTask t = ground(d, parse_problem(f.problem, d));
  std::size_t expanded = 0;
  for (auto _ : state) {
    SearchResult r = astar(t, {h, 0, 0});
    expanded = r.expanded;
    benchmark::DoNotOptimize(r.plan.size());
  }
  state.counters["expanded"] = static_cast<double>(expanded);
}
void BM_BlindAStarLogistics(benchmark::State& state) { search(state, Heuristic::Blind); }
void BM_AddAStarLogistics(benchmark::State& state) { search(state, Heuristic::Add); }

}  // namespace

BENCHMARK(BM_HookReachTamp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HookReachStacked)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ConstrainedPackingTamp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParseAndGround)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BlindAStarLogistics)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AddAStarLogistics)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
