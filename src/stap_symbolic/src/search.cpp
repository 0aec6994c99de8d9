#include "stap_symbolic/search.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <queue>
#include <unordered_map>

namespace stap::symbolic {

const char* to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::Found: return "found";
    case SearchStatus::Unsolvable: return "unsolvable";
    case SearchStatus::Timeout: return "timeout";
    case SearchStatus::ExpansionLimit: return "expansion limit";
  }
  return "?";
}

namespace {

constexpr long kInfinity = std::numeric_limits<long>::max() / 4;

/// Relaxed cost of a condition: positive literals by their atom costs (summed under and, min under or),
/// negative literals free.
long relaxed_cost(const GroundCondition& c, const std::vector<long>& cost) {
  long total = 0;
  for (int a : c.positive) {
    total += cost[static_cast<std::size_t>(a)];
    if (total >= kInfinity) return kInfinity;
  }
  if (c.tree.empty()) return total;
  auto node_cost = [&](auto&& self, int i) -> long {
    const GroundCondition::Node& n = c.tree[static_cast<std::size_t>(i)];
    if (n.kind == GroundCondition::Node::Kind::Literal) return n.positive ? cost[static_cast<std::size_t>(n.atom)] : 0;
    long acc = n.kind == GroundCondition::Node::Kind::And ? 0 : kInfinity;
    for (int k = 0; k < n.count; ++k) {
      long v = self(self, n.first + k);
      acc = n.kind == GroundCondition::Node::Kind::And ? std::min(kInfinity, acc + v) : std::min(acc, v);
    }
    return acc;
  };
  return std::min(kInfinity, total + node_cost(node_cost, 0));
}

}  // namespace

long add_heuristic(const GroundTask& task, const State& s) {
  std::vector<long> cost(task.atoms.size(), kInfinity);
  for (std::size_t a = 0; a < task.atoms.size(); ++a) {
    if (holds(s, static_cast<int>(a))) cost[a] = 0;
  }
  // Bellman-Ford style sweeps until no atom gets cheaper; tasks here have few ground actions.
  for (bool changed = true; changed;) {
    changed = false;
    for (const GroundAction& action : task.actions) {
      long pre = relaxed_cost(action.precondition, cost);
      if (pre >= kInfinity) continue;
      for (const GroundEffect& e : action.effects) {
        long c = pre + 1 + (e.conditional ? relaxed_cost(e.condition, cost) : 0);
        if (c >= kInfinity) continue;
        for (int a : e.add) {
          if (c < cost[static_cast<std::size_t>(a)]) {
            cost[static_cast<std::size_t>(a)] = c;
            changed = true;
          }
        }
      }
    }
  }
  long h = relaxed_cost(task.goal, cost);
  return h >= kInfinity ? -1 : h;
}

namespace {

struct StateHash {
  std::size_t operator()(const State& s) const {
    std::size_t h = 1469598103934665603ull;
    for (std::uint64_t w : s) h = (h ^ w) * 1099511628211ull ^ (h >> 29);
    return h;
  }
};

struct Entry {
  long f, h;
  std::size_t order;
  int node;
  bool operator>(const Entry& o) const {
    if (f != o.f) return f > o.f;
    if (h != o.h) return h > o.h;
    return order > o.order;
  }
};

}  // namespace

SearchResult astar(const GroundTask& task, const SearchOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  SearchResult result;
  struct Node {
    State state;
    long g;
    int parent, action;
    bool closed;
  };
  std::vector<Node> nodes;
  std::unordered_map<State, int, StateHash> index;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  auto heuristic = [&](const State& s) -> long {
    return options.heuristic == Heuristic::Blind ? 0 : add_heuristic(task, s);
  };
  auto add = [&](State s, long g, int parent, int action) {
    auto it = index.find(s);
    if (it != index.end()) {
      Node& old = nodes[static_cast<std::size_t>(it->second)];
      if (old.closed || old.g <= g) return;  // unit costs and consistent h=0; h_add reopens nothing either
      old.g = g;
      old.parent = parent;
      old.action = action;
      long h = heuristic(old.state);
      open.push({g + h, h, result.generated++, it->second});
      return;
    }
    long h = heuristic(s);
    if (h < 0) return;  // a dead end in the delete relaxation
    int id = static_cast<int>(nodes.size());
    index.emplace(s, id);
    nodes.push_back({std::move(s), g, parent, action, false});
    open.push({g + h, h, result.generated++, id});
  };
  add(task.initial, 0, -1, -1);
  while (!open.empty()) {
    Entry top = open.top();
    open.pop();
    Node& n = nodes[static_cast<std::size_t>(top.node)];
    if (n.closed || top.f - top.h != n.g) continue;  // a stale entry
    n.closed = true;
    if (task.is_goal(n.state)) {
      for (int i = top.node; nodes[static_cast<std::size_t>(i)].parent >= 0; i = nodes[static_cast<std::size_t>(i)].parent) {
        result.plan.push_back(nodes[static_cast<std::size_t>(i)].action);
      }
      std::reverse(result.plan.begin(), result.plan.end());
      result.status = SearchStatus::Found;
      return result;
    }
    if (options.max_expansions && result.expanded >= options.max_expansions) {
      result.status = SearchStatus::ExpansionLimit;
      return result;
    }
    if (options.timeout_s > 0 && (result.expanded & 63) == 0 &&
        std::chrono::duration<double>(Clock::now() - start).count() > options.timeout_s) {
      result.status = SearchStatus::Timeout;
      return result;
    }
    ++result.expanded;
    const State state = n.state;  // `nodes` may grow below
    const long g = n.g;
    for (std::size_t a = 0; a < task.actions.size(); ++a) {
      if (!task.applicable(task.actions[a], state)) continue;
      add(task.apply(task.actions[a], state), g + 1, top.node, static_cast<int>(a));
    }
  }
  result.status = SearchStatus::Unsolvable;
  return result;
}

}  // namespace stap::symbolic
