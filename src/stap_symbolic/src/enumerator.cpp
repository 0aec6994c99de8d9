#include "stap_symbolic/enumerator.hpp"

#include <algorithm>
#include <chrono>

namespace stap::symbolic {

const char* to_string(EnumerationStatus status) {
  switch (status) {
    case EnumerationStatus::Found: return "found";
    case EnumerationStatus::Exhausted: return "exhausted";
    case EnumerationStatus::Timeout: return "timeout";
    case EnumerationStatus::Deadline: return "deadline";
  }
  return "?";
}

SkeletonEnumerator::SkeletonEnumerator(const GroundTask& task, EnumeratorOptions options)
    : task_(task), options_(std::move(options)), words_(static_cast<std::size_t>(task.words)) {
  if (options_.max_depth < 0) throw stap::InvalidArgumentError("max_depth must be >= 0");
  if (options_.timeout_s < 0 || options_.deadline_s < 0) throw stap::InvalidArgumentError("timeouts must be >= 0");
  start_ = now();
  push(-1, -1, 0, task.initial);
}

double SkeletonEnumerator::now() const {
  if (options_.clock) return options_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void SkeletonEnumerator::push(int parent, int action, int depth, const State& s) {
  nodes_.push_back({parent, action, depth});
  states_.insert(states_.end(), s.begin(), s.end());
}

bool SkeletonEnumerator::on_path(int node, const State& s) const {
  for (int i = node; i >= 0; i = nodes_[static_cast<std::size_t>(i)].parent) {
    if (std::equal(s.begin(), s.end(), state(i))) return true;
  }
  return false;
}

EnumerationStatus SkeletonEnumerator::next(std::vector<int>& skeleton) {
  const double call_start = now();
  State s(words_), child;
  while (head_ < nodes_.size()) {
    double t = now();
    if (options_.deadline_s > 0 && t - start_ > options_.deadline_s) return EnumerationStatus::Deadline;
    if (options_.timeout_s > 0 && t - call_start > options_.timeout_s) return EnumerationStatus::Timeout;
    const int id = static_cast<int>(head_++);
    const Node node = nodes_[static_cast<std::size_t>(id)];
    std::copy(state(id), state(id) + words_, s.begin());
    if (task_.is_goal(s)) {
      // A goal node is yielded and never expanded: no skeleton passes through a goal state.
      skeleton.clear();
      for (int i = id; nodes_[static_cast<std::size_t>(i)].parent >= 0; i = nodes_[static_cast<std::size_t>(i)].parent) {
        skeleton.push_back(nodes_[static_cast<std::size_t>(i)].action);
      }
      std::reverse(skeleton.begin(), skeleton.end());
      return EnumerationStatus::Found;
    }
    if (node.depth >= options_.max_depth) continue;
    ++expanded_;
    for (std::size_t a = 0; a < task_.actions.size(); ++a) {
      const GroundAction& action = task_.actions[a];
      if (!task_.applicable(action, s)) continue;
      child = task_.apply(action, s);
      if (on_path(id, child)) continue;
      push(id, static_cast<int>(a), node.depth + 1, child);
    }
  }
  if (options_.deadline_s > 0 && now() - start_ > options_.deadline_s) return EnumerationStatus::Deadline;
  return EnumerationStatus::Exhausted;
}

}  // namespace stap::symbolic
