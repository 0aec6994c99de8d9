#include "stap_motion/transit_planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <random>

#include "stap_core/errors.hpp"
#include "stap_motion/inverse_kinematics.hpp"

namespace stap::motion {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* asString(TransitStatus status) {
  switch (status) {
    case TransitStatus::kSolved: return "solved";
    case TransitStatus::kStartOutOfLimits: return "start_out_of_limits";
    case TransitStatus::kGoalOutOfLimits: return "goal_out_of_limits";
    case TransitStatus::kStartInCollision: return "start_in_collision";
    case TransitStatus::kGoalInCollision: return "goal_in_collision";
    case TransitStatus::kNoIk: return "no_ik";
    case TransitStatus::kTimeout: return "timeout";
    case TransitStatus::kCancelled: return "cancelled";
    case TransitStatus::kPlannerError: return "planner_error";
  }
  return "unknown";
}

void TransitPlannerConfig::validate() const {
  const auto& names = transit_planner_names();
  if (std::find(names.begin(), names.end(), planner) == names.end()) {
    throw InvalidArgumentError("TransitPlannerConfig.planner: unknown planner '" + planner +
                               "' (RRTConnect, RRT, PRM, LBKPIECE1 or BITstar)");
  }
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(time_limit)) throw InvalidArgumentError("TransitPlannerConfig.time_limit must be > 0");
  if (max_checks < 0) throw InvalidArgumentError("TransitPlannerConfig.max_checks must be >= 0");
  if (!(range >= 0.0) || !std::isfinite(range)) throw InvalidArgumentError("TransitPlannerConfig.range must be >= 0");
  if (!(goal_bias >= 0.0 && goal_bias <= 1.0)) throw InvalidArgumentError("TransitPlannerConfig.goal_bias must be in [0, 1]");
  if (!positive(resolution) || resolution > 0.05) {
    throw InvalidArgumentError("TransitPlannerConfig.resolution must be in (0, 0.05] m");
  }
  if (ik_attempts < 1) throw InvalidArgumentError("TransitPlannerConfig.ik_attempts must be >= 1");
  if (max_goal_configurations < 1) {
    throw InvalidArgumentError("TransitPlannerConfig.max_goal_configurations must be >= 1");
  }
  if (!positive(ik_position_tolerance) || !positive(ik_orientation_tolerance)) {
    throw InvalidArgumentError("TransitPlannerConfig: IK tolerances must be > 0");
  }
  if (!(velocity_scale > 0.0 && velocity_scale <= 1.0) || !(acceleration_scale > 0.0 && acceleration_scale <= 1.0)) {
    throw InvalidArgumentError("TransitPlannerConfig: velocity_scale and acceleration_scale must be in (0, 1]");
  }
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string format(const char* fmt, double a, double b = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), fmt, a, b);
  return buffer;
}

std::string describe(const CollisionReport& r) {
  if (!r.collision) return "free";
  return r.robot_part + (r.self_collision ? " self-collides with " : " is within the margin of ") + r.object;
}

std::string joints_outside(const PandaModel& model, const JointVector& q) {
  for (int j = 0; j < 7; ++j) {
    if (q[j] < model.limits().lower[j] - 1e-9 || q[j] > model.limits().upper[j] + 1e-9) {
      return "joint " + std::to_string(j + 1) + format(" = %.4f is outside [%.4f, ", q[j], model.limits().lower[j]) +
             format("%.4f]", model.limits().upper[j]);
    }
  }
  return "";
}

void quiet_ompl() {
  static std::once_flag flag;
  // OMPL logs every solve at INFO; planning failures are reported through TransitStatus instead.
  std::call_once(flag, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
}

// ---- the OMPL side -------------------------------------------------------------------------------------------

JointVector to_joints(const ob::State* state) {
  const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  JointVector q;
  for (int j = 0; j < 7; ++j) q[j] = v[j];
  return q;
}

void from_joints(const JointVector& q, ob::State* state) {
  double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int j = 0; j < 7; ++j) v[j] = q[j];
}

// The checker behind a mutex: PRM checks states from its roadmap thread while the main thread also checks.
class SharedChecker {
 public:
  SharedChecker(CollisionChecker& checker, double resolution) : checker_(checker), resolution_(resolution) {}

  bool valid(const JointVector& q) {
    if (!checker_.model().within_limits(q, 1e-9)) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    return !checker_.in_collision(q);
  }

  // Intervals of a segment: consecutive checked configurations move no point more than the resolution.
  int intervals(const JointVector& a, const JointVector& b) const {
    const double d = checker_.max_displacement(a, b);
    return std::max(1, static_cast<int>(std::ceil(d / resolution_ - 1e-12)));
  }

  std::int64_t checks() {
    std::lock_guard<std::mutex> lock(mutex_);
    return checker_.checks();
  }

 private:
  CollisionChecker& checker_;
  double resolution_;
  std::mutex mutex_;
};

class ValidityChecker final : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, SharedChecker& checker)
      : ob::StateValidityChecker(si), checker_(checker) {}
  bool isValid(const ob::State* state) const override { return checker_.valid(to_joints(state)); }

 private:
  SharedChecker& checker_;
};

// Checks the straight segment at the workspace resolution (CollisionChecker::max_displacement), the end
// state first and then by bisection, as OMPL's DiscreteMotionValidator does with its own fixed spacing.
class LeverArmMotionValidator final : public ob::MotionValidator {
 public:
  LeverArmMotionValidator(const ob::SpaceInformationPtr& si, SharedChecker& checker)
      : ob::MotionValidator(si), checker_(checker) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const JointVector a = to_joints(s1);
    const JointVector b = to_joints(s2);
    if (!checker_.valid(b)) {
      ++invalid_;
      return false;
    }
    const int n = checker_.intervals(a, b);
    // Bisection order over the interior points 1 .. n−1.
    std::vector<std::pair<int, int>> queue;
    if (n > 1) queue.emplace_back(1, n - 1);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const auto [lo, hi] = queue[head];
      const int mid = (lo + hi) / 2;
      if (!checker_.valid(a + (static_cast<double>(mid) / n) * (b - a))) {
        ++invalid_;
        return false;
      }
      if (lo < mid) queue.emplace_back(lo, mid - 1);
      if (mid < hi) queue.emplace_back(mid + 1, hi);
    }
    ++valid_;
    return true;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const JointVector a = to_joints(s1);
    const JointVector b = to_joints(s2);
    const int n = checker_.intervals(a, b);
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      if (!checker_.valid(a + t * (b - a))) {
        last_valid.second = static_cast<double>(k - 1) / n;
        if (last_valid.first != nullptr) from_joints(a + last_valid.second * (b - a), last_valid.first);
        ++invalid_;
        return false;
      }
    }
    ++valid_;
    return true;
  }

 private:
  SharedChecker& checker_;
};

// A uniform sampler whose generator is seeded explicitly instead of from OMPL's process-wide seed sequence.
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// The hand position: LBKPIECE1's projection (a workspace grid of 5 cm cells).
class HandProjection final : public ob::ProjectionEvaluator {
 public:
  HandProjection(const ob::StateSpace* space, const PandaModel& model) : ob::ProjectionEvaluator(space), model_(model) {}
  unsigned int getDimension() const override { return 3; }
  void defaultCellSizes() override { cellSizes_ = {0.05, 0.05, 0.05}; }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    const Eigen::Vector3d p = model_.flange_pose(to_joints(state)).translation();
    projection[0] = p.x();
    projection[1] = p.y();
    projection[2] = p.z();
  }

 private:
  const PandaModel& model_;
};

// Planners and the simplifier keep their generators protected; these expose a seed.
template <class Base>
class Seeded final : public Base {
 public:
  using Base::Base;
  void seed(std::uint32_t s) { this->rng_.setLocalSeed(s); }
};

class SeededSimplifier final : public og::PathSimplifier {
 public:
  using og::PathSimplifier::PathSimplifier;
  void seed(std::uint32_t s) { rng_.setLocalSeed(s); }
};

std::uint32_t derive_seed(std::uint64_t seed, std::uint32_t stream) {
  // SplitMix64 finaliser: distinct, well-mixed, non-zero 32-bit seeds per stream.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  const auto s = static_cast<std::uint32_t>(z);
  return s == 0 ? 1u : s;
}

ob::PlannerPtr make_planner(const TransitPlannerConfig& config, const ob::SpaceInformationPtr& si) {
  const bool seeded = config.deterministic;
  const std::uint32_t seed = derive_seed(config.seed, 1000);
  if (config.planner == "RRTConnect") {
    auto p = std::make_shared<Seeded<og::RRTConnect>>(si);
    if (config.range > 0) p->setRange(config.range);
    if (seeded) p->seed(seed);
    return p;
  }
  if (config.planner == "RRT") {
    auto p = std::make_shared<Seeded<og::RRT>>(si);
    if (config.range > 0) p->setRange(config.range);
    p->setGoalBias(config.goal_bias);
    if (seeded) p->seed(seed);
    return p;
  }
  if (config.planner == "PRM") {
    auto p = std::make_shared<Seeded<og::PRM>>(si);
    if (seeded) p->seed(seed);
    return p;
  }
  if (config.planner == "LBKPIECE1") {
    auto p = std::make_shared<Seeded<og::LBKPIECE1>>(si);
    if (config.range > 0) p->setRange(config.range);
    if (seeded) p->seed(seed);
    return p;
  }
  if (config.planner == "BITstar") {
    auto p = std::make_shared<og::BITstar>(si);
    p->setStopOnSolnImprovement(true);
    return p;
  }
  throw InvalidArgumentError("unknown planner '" + config.planner + "'");
}

// Start checks shared by every query: within the limits and collision-free.
bool start_ok(CollisionChecker& checker, const JointVector& start, TransitResult* result) {
  const PandaModel& model = checker.model();
  if (const std::string why = joints_outside(model, start); !why.empty()) {
    result->status = TransitStatus::kStartOutOfLimits;
    result->message = "start " + why;
    return false;
  }
  const CollisionReport at_start = checker.check(model.clamp_to_limits(start));
  if (at_start.collision) {
    result->status = TransitStatus::kStartInCollision;
    result->message = "at the start " + describe(at_start);
    return false;
  }
  return true;
}

}  // namespace

// ---- TransitPlanner -------------------------------------------------------------------------------------------

TransitPlanner::TransitPlanner(TransitPlannerConfig config) : config_(std::move(config)) {
  config_.validate();
  quiet_ompl();
}

TerminationCondition TransitPlanner::default_termination() const {
  return TerminationCondition::after(config_.time_limit).max_checks(config_.max_checks);
}

bool TransitPlanner::segment_free(CollisionChecker& checker, const JointVector& a, const JointVector& b) const {
  const PandaModel& model = checker.model();
  const double d = checker.max_displacement(a, b);
  const int n = std::max(1, static_cast<int>(std::ceil(d / config_.resolution - 1e-12)));
  // The end first (the likeliest to collide when the start is free), then the interior in order.
  if (!model.within_limits(b, 1e-9) || checker.in_collision(b)) return false;
  for (int k = 1; k < n; ++k) {
    const JointVector q = a + (static_cast<double>(k) / n) * (b - a);
    if (!model.within_limits(q, 1e-9) || checker.in_collision(q)) return false;
  }
  return true;
}

TransitResult TransitPlanner::plan(CollisionChecker& checker, const JointVector& start, const JointVector& goal) const {
  return plan(checker, start, goal, default_termination());
}

TransitResult TransitPlanner::plan(CollisionChecker& checker, const JointVector& start, const JointVector& goal,
                                   const TerminationCondition& termination) const {
  if (!start.allFinite()) throw InvalidArgumentError("transit plan: the start joints are not finite");
  if (!goal.allFinite()) throw InvalidArgumentError("transit plan: the goal joints are not finite");
  TransitResult result;
  result.goal = goal;
  const PandaModel& model = checker.model();
  if (!start_ok(checker, start, &result)) return result;
  if (const std::string why = joints_outside(model, goal); !why.empty()) {
    result.status = TransitStatus::kGoalOutOfLimits;
    result.message = "goal " + why;
    return result;
  }
  const CollisionReport at_goal = checker.check(model.clamp_to_limits(goal));
  if (at_goal.collision) {
    result.status = TransitStatus::kGoalInCollision;
    result.message = "at the goal " + describe(at_goal);
    return result;
  }
  return plan_to_goals(checker, start, {model.clamp_to_limits(goal)}, termination, std::move(result));
}

TransitResult TransitPlanner::plan_to_pose(CollisionChecker& checker, const JointVector& start,
                                           const Eigen::Isometry3d& goal_pose) const {
  return plan_to_pose(checker, start, goal_pose, default_termination());
}

TransitResult TransitPlanner::plan_to_pose(CollisionChecker& checker, const JointVector& start,
                                           const Eigen::Isometry3d& goal_pose,
                                           const TerminationCondition& termination) const {
  if (!start.allFinite()) throw InvalidArgumentError("transit plan: the start joints are not finite");
  const auto t0 = Clock::now();
  const std::int64_t checks0 = checker.checks();
  TransitResult result;
  if (!start_ok(checker, start, &result)) {
    result.collision_checks = checker.checks() - checks0;
    result.total_time = seconds_since(t0);
    return result;
  }
  TransitStatus status = TransitStatus::kNoIk;
  std::string message;
  const std::vector<JointVector> goals = goal_configurations(checker, start, goal_pose, &status, &message);
  result.ik_time = seconds_since(t0);
  if (goals.empty()) {
    result.status = status;
    result.message = message;
    result.collision_checks = checker.checks() - checks0;
    result.total_time = seconds_since(t0);
    return result;
  }
  result.goal = goals.front();
  TransitResult planned = plan_to_goals(checker, start, goals, termination, std::move(result));
  planned.total_time = seconds_since(t0);
  planned.collision_checks = checker.checks() - checks0;
  return planned;
}

std::vector<JointVector> TransitPlanner::goal_configurations(CollisionChecker& checker, const JointVector& start,
                                                             const Eigen::Isometry3d& goal_pose, TransitStatus* status,
                                                             std::string* message) const {
  if (!goal_pose.matrix().allFinite()) throw InvalidArgumentError("transit plan: the goal pose is not finite");
  const Eigen::Matrix3d r = goal_pose.linear();
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || r.determinant() < 0) {
    throw InvalidArgumentError("transit plan: the goal pose's rotation is not orthonormal");
  }
  const PandaModel& model = checker.model();
  IkOptions options;
  options.position_tolerance = config_.ik_position_tolerance;
  options.orientation_tolerance = config_.ik_orientation_tolerance;
  options.restarts = 0;  // the seeds below are the restarts
  std::vector<JointVector> seeds{model.clamp_to_limits(start), PandaModel::home()};
  std::mt19937_64 rng(derive_seed(config_.seed, 7));
  for (int k = 2; k < config_.ik_attempts; ++k) {
    JointVector q;
    for (int j = 0; j < 7; ++j) {
      q[j] = std::uniform_real_distribution<double>(model.limits().lower[j], model.limits().upper[j])(rng);
    }
    seeds.push_back(q);
  }
  seeds.resize(std::min<std::size_t>(seeds.size(), static_cast<std::size_t>(config_.ik_attempts)));

  std::vector<JointVector> goals;
  int converged = 0;
  std::string best_failure;
  double best_error = std::numeric_limits<double>::infinity();
  CollisionReport collision;
  for (std::size_t k = 0; k < seeds.size() && static_cast<int>(goals.size()) < config_.max_goal_configurations; ++k) {
    options.seed = derive_seed(config_.seed, 100 + static_cast<std::uint32_t>(k));
    const IkResult ik = solve_ik(model, goal_pose, seeds[k], options);
    if (!ik.ok()) {
      if (ik.position_error < best_error) {
        best_error = ik.position_error;
        best_failure = ik.message;
      }
      if (ik.status == IkStatus::kUnreachable) break;  // no seed can help
      continue;
    }
    ++converged;
    const JointVector q = model.clamp_to_limits(ik.joints);
    bool duplicate = false;
    for (const JointVector& g : goals) duplicate = duplicate || (g - q).cwiseAbs().maxCoeff() < 0.05;
    if (duplicate) continue;
    const CollisionReport report = checker.check(q);
    if (report.collision) {
      if (!collision.collision) collision = report;
      continue;
    }
    goals.push_back(q);
  }
  std::sort(goals.begin(), goals.end(), [&](const JointVector& a, const JointVector& b) {
    return (a - start).norm() < (b - start).norm();
  });
  if (goals.empty()) {
    if (converged == 0) {
      if (status) *status = TransitStatus::kNoIk;
      if (message) *message = "no IK solution for the goal pose: " + best_failure;
    } else {
      if (status) *status = TransitStatus::kGoalInCollision;
      if (message) {
        *message = "every IK solution of the goal pose collides (" + std::to_string(converged) +
                   " converged; e.g. " + describe(collision) + ")";
      }
    }
  }
  return goals;
}

TransitResult TransitPlanner::plan_to_goals(CollisionChecker& checker, const JointVector& start,
                                            const std::vector<JointVector>& goals,
                                            const TerminationCondition& termination, TransitResult result) const {
  const auto t0 = Clock::now();
  const std::int64_t checks0 = checker.checks();
  const PandaModel& model = checker.model();
  const auto finish = [&](TransitResult r) {
    r.collision_checks = checker.checks() - checks0;
    r.total_time = seconds_since(t0) + r.ik_time;
    return r;
  };
  if (!start_ok(checker, start, &result)) return finish(std::move(result));
  const JointVector q0 = model.clamp_to_limits(start);
  const JointVector vmax = model.limits().max_velocity * config_.velocity_scale;
  const JointVector amax = model.limits().max_acceleration * config_.acceleration_scale;

  if (config_.try_straight_line) {
    for (const JointVector& goal : goals) {
      if (segment_free(checker, q0, goal)) {
        result.status = TransitStatus::kSolved;
        result.straight_line = true;
        result.goal = goal;
        result.path = {q0, goal};
        result.raw_waypoints = 2;
        result.trajectory = time_parameterize(result.path, vmax, amax);
        return finish(std::move(result));
      }
    }
  }

  // ---- OMPL ----
  auto space = std::make_shared<ob::RealVectorStateSpace>(7);
  ob::RealVectorBounds bounds(7);
  for (int j = 0; j < 7; ++j) {
    bounds.setLow(j, model.limits().lower[j]);
    bounds.setHigh(j, model.limits().upper[j]);
  }
  space->setBounds(bounds);
  if (config_.deterministic) {
    // Each sampler the planner allocates gets its own stream of the query's seed.
    auto counter = std::make_shared<std::uint32_t>(0);
    const std::uint64_t seed = config_.seed;
    space->setStateSamplerAllocator([counter, seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
      return std::make_shared<SeededSampler>(s, derive_seed(seed, (*counter)++));
    });
  }
  space->registerDefaultProjection(std::make_shared<HandProjection>(space.get(), model));
  auto si = std::make_shared<ob::SpaceInformation>(space);
  SharedChecker shared(checker, config_.resolution);
  si->setStateValidityChecker(std::make_shared<ValidityChecker>(si, shared));
  si->setMotionValidator(std::make_shared<LeverArmMotionValidator>(si, shared));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(space);
  from_joints(q0, s.get());
  pdef->addStartState(s);
  auto goal_states = std::make_shared<ob::GoalStates>(si);
  for (const JointVector& g : goals) {
    ob::ScopedState<> gs(space);
    from_joints(g, gs.get());
    goal_states->addState(gs);
  }
  goal_states->setThreshold(1e-9);
  pdef->setGoal(goal_states);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  // Any path satisfies: optimising planners (BITstar) stop at their first solution.
  objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr planner = make_planner(config_, si);
  planner->setProblemDefinition(pdef);
  planner->setup();
  result.planner = config_.planner;
  const ob::PlannerTerminationCondition ptc(
      [&termination, &shared, checks0] { return termination.reached(shared.checks() - checks0); });
  const auto plan_start = Clock::now();
  ob::PlannerStatus status;
  try {
    status = planner->solve(ptc);
  } catch (const ompl::Exception& e) {
    result.status = TransitStatus::kPlannerError;
    result.message = std::string(config_.planner) + ": " + e.what();
    result.planning_time = seconds_since(plan_start);
    return finish(std::move(result));
  }
  result.planning_time = seconds_since(plan_start);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    const char* reason = termination.reason(shared.checks() - checks0);
    if (std::string(reason) == "cancelled") {
      result.status = TransitStatus::kCancelled;
      result.message = "cancelled after " + format("%.3f s", result.planning_time);
    } else if (status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION ||
               *reason != '\0') {
      result.status = TransitStatus::kTimeout;
      result.message = config_.planner + " found no collision-free path within the " +
                       (*reason != '\0' ? std::string(reason) : std::string("budget")) +
                       format(" (%.3f s, %.0f collision checks)", result.planning_time,
                              static_cast<double>(shared.checks() - checks0));
    } else {
      result.status = TransitStatus::kPlannerError;
      result.message = config_.planner + ": " + status.asString();
    }
    return finish(std::move(result));
  }

  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  result.raw_waypoints = static_cast<int>(path->getStateCount());
  const auto simplify_start = Clock::now();
  if (config_.simplify && path->getStateCount() > 2) {
    SeededSimplifier simplifier(si, pdef->getGoal());
    if (config_.deterministic) simplifier.seed(derive_seed(config_.seed, 2000));
    simplifier.reduceVertices(*path);
    simplifier.shortcutPath(*path);
  }
  std::vector<JointVector> waypoints;
  for (std::size_t i = 0; i < path->getStateCount(); ++i) waypoints.push_back(to_joints(path->getState(i)));
  if (config_.simplify && waypoints.size() > 2) {
    // Greedy pass: from each kept waypoint, jump to the farthest later one in sight.
    std::vector<JointVector> greedy{waypoints.front()};
    std::size_t i = 0;
    while (i + 1 < waypoints.size()) {
      std::size_t j = waypoints.size() - 1;
      while (j > i + 1 && !segment_free(checker, waypoints[i], waypoints[j])) --j;
      greedy.push_back(waypoints[j]);
      i = j;
    }
    waypoints = std::move(greedy);
  }
  result.simplification_time = seconds_since(simplify_start);
  // The path ends exactly on one of the goals (the goal tree is rooted there); report which.
  result.goal = goals.front();
  double nearest = std::numeric_limits<double>::infinity();
  for (const JointVector& g : goals) {
    const double d = (g - waypoints.back()).norm();
    if (d < nearest) {
      nearest = d;
      result.goal = g;
    }
  }
  waypoints.back() = result.goal;
  waypoints.front() = q0;
  result.path = std::move(waypoints);
  result.status = TransitStatus::kSolved;
  result.trajectory = time_parameterize(result.path, vmax, amax);
  return finish(std::move(result));
}

}  // namespace stap::motion
