#include "stap_sim/transit_free_space_planner.hpp"

#include <chrono>
#include <cmath>
#include <cstring>

#include "stap_core/errors.hpp"

namespace stap::sim {
namespace {

void append(std::string* key, const void* data, std::size_t size) {
  key->append(static_cast<const char*>(data), size);
}
void append(std::string* key, double value) { append(key, &value, sizeof(value)); }
void append(std::string* key, const std::string& text) {
  const std::uint64_t n = text.size();
  append(key, &n, sizeof(n));
  key->append(text);
}

// Everything the answer depends on, as exact bytes.
std::string cache_key(const motion::JointVector& start, const motion::JointVector& goal, const FreeSpaceScene& scene) {
  std::string key;
  key.reserve(64 * (scene.objects.size() + 4));
  for (int j = 0; j < 7; ++j) append(&key, start[j]);
  for (int j = 0; j < 7; ++j) append(&key, goal[j]);
  for (const SceneObject& o : scene.objects) {
    append(&key, o.name);
    const int kind = static_cast<int>(o.kind);
    append(&key, &kind, sizeof(kind));
    for (double f : o.state.to_features()) append(&key, f);
    append(&key, o.state.pose.orientation.w());  // to_features keeps only the rotation vector
  }
  append(&key, scene.held_object);
  for (int i = 0; i < 16; ++i) append(&key, scene.held_in_end_effector.matrix().data()[i]);
  append(&key, scene.gripper_opening);
  return key;
}

}  // namespace

TransitFreeSpacePlanner::TransitFreeSpacePlanner(TransitFreeSpacePlannerOptions options)
    : options_(std::move(options)), planner_(options_.planner) {
  if (!(options_.margin >= 0.0) || !std::isfinite(options_.margin)) {
    throw InvalidArgumentError("TransitFreeSpacePlanner: margin must be a finite value >= 0");
  }
}

TransitFreeSpaceStats TransitFreeSpacePlanner::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

motion::TransitResult TransitFreeSpacePlanner::last_result() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_;
}

FreeSpacePath TransitFreeSpacePlanner::plan(const motion::PandaModel& model, const motion::JointVector& start,
                                            const motion::JointVector& goal, CollisionQuery& query) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.calls;
  }
  // 1. The straight line, judged by the simulator itself.
  FreeSpacePath straight = straight_.plan(model, start, goal, query);
  if (straight.ok) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.straight_line;
    return straight;
  }
  const std::optional<FreeSpaceScene> scene = query.scene();
  if (!scene) return straight;

  // 2. The cache.
  const std::string key = options_.cache_size > 0 ? cache_key(start, goal, *scene) : std::string();
  if (options_.cache_size > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto hit = index_.find(key);
    if (hit != index_.end()) {
      lru_.splice(lru_.begin(), lru_, hit->second);
      ++stats_.cache_hits;
      return hit->second->second;
    }
  }

  // 3. Transit planning over the query's scene.
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<SceneObject> objects;
  std::optional<motion::AttachedObject> held;
  for (const SceneObject& o : scene->objects) {
    if (!scene->held_object.empty() && o.name == scene->held_object) {
      held = motion::AttachedObject{o, scene->held_in_end_effector};
    } else {
      objects.push_back(o);
    }
  }
  motion::CollisionCheckerOptions checker_options;
  checker_options.margin = options_.margin;
  checker_options.gripper_opening = scene->gripper_opening;
  motion::CollisionChecker checker(model, objects, checker_options);
  if (held) checker.attach(*held);
  motion::TransitResult result = planner_.plan(checker, start, goal);
  if ((result.status == motion::TransitStatus::kStartInCollision ||
       result.status == motion::TransitStatus::kGoalInCollision) &&
      options_.margin > 0.0) {
    // The arm already stands (or must end) within the margin of something: plan for contact only.
    checker.set_margin(0.0);
    result = planner_.plan(checker, start, goal);
  }

  FreeSpacePath path;
  if (result.ok()) {
    // 4. The simulator's own check of every segment.
    path.ok = true;
    path.waypoints = result.path;
    for (std::size_t i = 0; i + 1 < result.path.size() && path.ok; ++i) {
      const FreeSpacePath segment = straight_.plan(model, result.path[i], result.path[i + 1], query);
      if (!segment.ok) {
        path.ok = false;
        path.waypoints.clear();
        path.blocking_object = segment.blocking_object;
        path.message = "the planned path fails the simulator's check on segment " + std::to_string(i + 1) + ": " +
                       segment.message;
      }
    }
  } else {
    path.blocking_object = straight.blocking_object;
    path.message = std::string("transit planning: ") + motion::asString(result.status) + ": " + result.message;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.planned;
  if (!path.ok) ++stats_.failures;
  stats_.planning_time += seconds;
  last_ = std::move(result);
  if (options_.cache_size > 0) {
    lru_.emplace_front(key, path);
    index_[key] = lru_.begin();
    while (lru_.size() > options_.cache_size) {
      index_.erase(lru_.back().first);
      lru_.pop_back();
    }
  }
  return path;
}

}  // namespace stap::sim
