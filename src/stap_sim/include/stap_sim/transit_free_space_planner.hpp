#pragma once

/// @file
/// The OMPL-backed free-space planner of the simulator: every free-space move of a primitive goes through
/// transit planning (stap_motion/transit_planner.hpp), the contact phases are unchanged.
///
/// plan(), step by step:
///   1. The straight joint-space line, checked by the simulator's own query (exactly what
///      StraightLineJointPlanner does). Free: that line is the path, no planning (the common case, so the
///      primitive execution rates stay those of the straight-line planner).
///   2. Blocked: a cached answer for the same (start, goal, scene, held object, opening), if any.
///   3. Otherwise a stap::motion::CollisionChecker over the query's scene (the full arm, the pads at their
///      opening, the held object attached, `margin` of clearance; when the start or the goal already lies
///      within the margin, once more with contact-only checking) and a TransitPlanner query to the goal.
///   4. The planned path is checked segment by segment with the simulator's query (its resolution, its
///      geometry): the physics world has the last word.
/// A failure comes back as !ok with the transit status and message, which the simulator reports as the
/// primitive failure kNoCollisionFreePath.
///
/// Determinism: queries are seeded and budgeted by collision checks (`planner.max_checks`) before wall time,
/// so a primitive's outcome stays a pure function of (snapshot, call, seed, config) unless the generous time
/// limit binds first.

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "stap_motion/transit_planner.hpp"
#include "stap_sim/free_space_motion.hpp"

namespace stap::sim {

struct TransitFreeSpacePlannerOptions {
  /// The transit query (planner, budgets, resolution, seed). The default budget here is deterministic:
  /// 200 000 collision checks, with 5 s of wall time as a safety net.
  motion::TransitPlannerConfig planner = default_planner();
  /// Clearance kept from the scene [m].
  double margin = 0.01;
  /// Planned answers kept (least recently used first out); 0 disables the cache.
  std::size_t cache_size = 64;

  static motion::TransitPlannerConfig default_planner() {
    motion::TransitPlannerConfig c;
    c.time_limit = 5.0;
    c.max_checks = 200000;
    return c;
  }
};

/// What a TransitFreeSpacePlanner did so far.
struct TransitFreeSpaceStats {
  std::int64_t calls = 0;
  /// Answered by the straight line, by the cache, by planning (solved or not).
  std::int64_t straight_line = 0;
  std::int64_t cache_hits = 0;
  std::int64_t planned = 0;
  std::int64_t failures = 0;
  /// Wall time spent in planning (step 3) [s].
  double planning_time = 0.0;
};

class TransitFreeSpacePlanner final : public FreeSpacePlanner {
 public:
  /// @throws stap::InvalidArgumentError for an invalid planner config or a negative margin.
  explicit TransitFreeSpacePlanner(TransitFreeSpacePlannerOptions options = {});

  FreeSpacePath plan(const motion::PandaModel& model, const motion::JointVector& start,
                     const motion::JointVector& goal, CollisionQuery& query) override;

  const TransitFreeSpacePlannerOptions& options() const { return options_; }
  TransitFreeSpaceStats stats() const;
  /// The full result of the last planning query (step 3), e.g. for pictures and diagnostics.
  motion::TransitResult last_result() const;

 private:
  TransitFreeSpacePlannerOptions options_;
  motion::TransitPlanner planner_;
  StraightLineJointPlanner straight_;

  mutable std::mutex mutex_;
  TransitFreeSpaceStats stats_;
  motion::TransitResult last_;
  // LRU cache: key bytes → path.
  std::list<std::pair<std::string, FreeSpacePath>> lru_;
  std::unordered_map<std::string, std::list<std::pair<std::string, FreeSpacePath>>::iterator> index_;
};

}  // namespace stap::sim
