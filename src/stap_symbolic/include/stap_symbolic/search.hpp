#pragma once

#include <cstddef>
#include <vector>

#include "stap_symbolic/task.hpp"

namespace stap::symbolic {

enum class Heuristic {
  Blind,  ///< h = 0: A* is uniform-cost search, plans are optimal (unit costs)
  Add,    ///< h_add (additive, inadmissible): usually far fewer expansions, any valid plan
};

struct SearchOptions {
  Heuristic heuristic = Heuristic::Blind;
  double timeout_s = 0.0;          ///< 0: none
  std::size_t max_expansions = 0;  ///< 0: none
};

enum class SearchStatus { Found, Unsolvable, Timeout, ExpansionLimit };

struct SearchResult {
  SearchStatus status = SearchStatus::Unsolvable;
  std::vector<int> plan;  ///< ground action indices
  std::size_t expanded = 0, generated = 0;
};

/// A* with duplicate detection over unit-cost actions. Ties on f go to the lower h, then to the earlier
/// generated node, so results are deterministic.
SearchResult astar(const GroundTask& task, const SearchOptions& options = {});

/// h_add of `s`: the sum over goal literals of their relaxed costs (negative literals cost 0); -1 when the
/// goal is unreachable even in the delete relaxation (then no plan exists from `s`).
long add_heuristic(const GroundTask& task, const State& s);

const char* to_string(SearchStatus status);

}  // namespace stap::symbolic
