#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "stap_symbolic/task.hpp"

namespace stap::symbolic {

struct EnumeratorOptions {
  int max_depth = 4;         ///< at most this many actions in a skeleton (the reference's evaluation: 4)
  double timeout_s = 10.0;   ///< per next(), restarting with every call (the reference's 10 s); 0: none
  double deadline_s = 0.0;   ///< over the enumerator's life, from construction; 0: none
  /// Seconds on a monotonic clock; empty: std::chrono::steady_clock. Tests inject a fake one.
  std::function<double()> clock;
};

enum class EnumerationStatus {
  Found,      ///< next() filled a skeleton
  Exhausted,  ///< no further skeleton within max_depth
  Timeout,    ///< this call ran past timeout_s; calling next() again resumes where it stopped
  Deadline,   ///< the total deadline has passed; every further call says so
};

/// The reference's lazy skeleton enumeration: breadth-first tree search without a closed list. Children
/// come in action declaration order, then parameter tuples (GroundTask order); a node whose state is a goal
/// is yielded and never expanded; a child whose state already occurs on its own path from the root is
/// dropped (plans are loopless); nodes at depth max_depth are not expanded. Skeletons therefore come in
/// order of length, and within a length in the order of their first differing action.
class SkeletonEnumerator {
 public:
  explicit SkeletonEnumerator(const GroundTask& task, EnumeratorOptions options = {});

  EnumerationStatus next(std::vector<int>& skeleton);

  std::size_t expanded() const { return expanded_; }
  std::size_t generated() const { return nodes_.size(); }

 private:
  struct Node {
    int parent;
    int action;
    int depth;
  };
  const std::uint64_t* state(int node) const { return states_.data() + static_cast<std::size_t>(node) * words_; }
  bool on_path(int node, const State& s) const;
  void push(int parent, int action, int depth, const State& s);
  double now() const;

  const GroundTask& task_;
  EnumeratorOptions options_;
  std::size_t words_;
  std::vector<Node> nodes_;
  std::vector<std::uint64_t> states_;
  std::size_t head_ = 0;  // nodes_ is also the FIFO queue: nodes [head_, size) wait to be popped
  std::size_t expanded_ = 0;
  double start_;
};

const char* to_string(EnumerationStatus status);

}  // namespace stap::symbolic
