#include "stap_motion/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Cholesky>

#include "stap_core/geometry.hpp"

namespace stap::motion {

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::kSuccess:
      return "success";
    case IkStatus::kUnreachable:
      return "unreachable";
    case IkStatus::kJointLimits:
      return "joint_limits";
    case IkStatus::kNoConvergence:
      return "no_convergence";
  }
  return "unknown";
}

namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Jacobian = Eigen::Matrix<double, 6, 7>;

// Largest task-space correction requested per iteration. Far from the target a full Gauss–Newton step
// overshoots through the arm's nonlinearity; short steps keep the linearisation honest.
constexpr double kMaxPositionStep = 0.1;     // m
constexpr double kMaxOrientationStep = 0.5;  // rad
constexpr double kMaxJointStep = 0.5;        // rad, per joint
// Damping grows on rejected steps; beyond this the attempt is stuck (typically pinned at limits).
constexpr double kMaxDamping = 10.0;
// Null-space posture pull: projector damping, largest step (rad, 2-norm), and the error (in multiples of the
// tolerances) below which the pull is off.
constexpr double kProjectorDamping = 1e-6;
constexpr double kMaxNullStep = 0.1;
constexpr double kNullSpaceActiveAbove = 20.0;
// A joint within this of a limit counts as "at" it (rad).
constexpr double kAtLimit = 1e-9;
// Stagnation test: every kStagnationWindow iterations the weighted squared error must have dropped below
// kStagnationRatio times its value at the previous check.
constexpr int kStagnationWindow = 20;
constexpr double kStagnationRatio = 0.25;

struct Evaluation {
  Vector6 error;  // [position (m); orientation (rad, rotation vector)], world frame
  Jacobian jacobian;
  double position_error = 0.0;
  double orientation_error = 0.0;
  double cost = 0.0;  // weighted squared error
};

class Solver {
 public:
  Solver(const PandaModel& model, const Eigen::Isometry3d& target, const IkOptions& options)
      : model_(model),
        target_position_(target.translation()),
        target_rotation_(target.linear()),
        options_(options) {
    posture_ = PandaModel::home();
    // Joint 1 faces the target (as the reference's null-space target atan2(y, x)); keep home's 0 right above
    // the base, where the heading is undefined.
    if (std::hypot(target_position_.x(), target_position_.y()) > 1e-6) {
      posture_[0] = std::clamp(std::atan2(target_position_.y(), target_position_.x()), model.limits().lower[0],
                               model.limits().upper[0]);
    }
  }

  const JointVector& posture() const { return posture_; }

  Evaluation evaluate(const JointVector& q) const {
    Evaluation e;
    Eigen::Isometry3d pose;
    model_.end_effector_pose_and_jacobian(q, &pose, &e.jacobian);
    e.error.head<3>() = target_position_ - pose.translation();
    const Eigen::Quaterniond rotation_error(target_rotation_ * pose.linear().transpose());
    e.error.tail<3>() = axis_angle_from_quaternion(rotation_error);
    e.position_error = e.error.head<3>().norm();
    e.orientation_error = e.error.tail<3>().norm();
    const double w = options_.orientation_weight;
    e.cost = e.position_error * e.position_error + w * w * e.orientation_error * e.orientation_error;
    return e;
  }

  bool converged(const Evaluation& e) const {
    return e.position_error <= options_.position_tolerance && e.orientation_error <= options_.orientation_tolerance;
  }

  /// One damped-least-squares step from `q`. Joints in `frozen` take no part (their Jacobian columns are
  /// zeroed), which is how joints pinned at a limit are kept from soaking up the step.
  JointVector step(const JointVector& q, const Evaluation& current, double damping, double null_scale,
                   const Eigen::Matrix<bool, 7, 1>& frozen) const {
    const double w = options_.orientation_weight;
    Vector6 task = current.error;
    if (current.position_error > kMaxPositionStep) task.head<3>() *= kMaxPositionStep / current.position_error;
    if (current.orientation_error > kMaxOrientationStep) {
      task.tail<3>() *= kMaxOrientationStep / current.orientation_error;
    }
    task.tail<3>() *= w;
    Jacobian weighted = current.jacobian;
    weighted.bottomRows<3>() *= w;
    for (int i = 0; i < 7; ++i) {
      if (frozen[i]) weighted.col(i).setZero();
    }
    const Eigen::Matrix<double, 6, 6> gram = weighted * weighted.transpose();

    // Damped least squares: dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e.
    Eigen::Matrix<double, 6, 6> damped = gram;
    damped.diagonal().array() += damping * damping;
    JointVector dq = weighted.transpose() * Eigen::LDLT<Eigen::Matrix<double, 6, 6>>(damped).solve(task);

    // Posture pull projected onto the task's null space. The projector uses its own, tiny damping: with the
    // task's λ it would leak ~λ²/σ² of the pull into the task and stall convergence at ~0.2 mm. Moving along
    // the null space still shifts the pose to second order, so the pull is bounded, and switched off near the
    // target to let the last iterations converge quadratically.
    if (null_scale > 0.0 && (current.position_error > kNullSpaceActiveAbove * options_.position_tolerance ||
                             current.orientation_error > kNullSpaceActiveAbove * options_.orientation_tolerance)) {
      Eigen::Matrix<double, 6, 6> nearly_exact = gram;
      nearly_exact.diagonal().array() += kProjectorDamping * kProjectorDamping;
      JointVector pull = options_.nullspace_gain * (posture_ - q);
      for (int i = 0; i < 7; ++i) {
        if (frozen[i]) pull[i] = 0.0;
      }
      pull -= weighted.transpose() * Eigen::LDLT<Eigen::Matrix<double, 6, 6>>(nearly_exact).solve(weighted * pull);
      const double pull_norm = pull.norm();
      if (pull_norm > kMaxNullStep) pull *= kMaxNullStep / pull_norm;
      dq += null_scale * pull;
    }
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > kMaxJointStep) dq *= kMaxJointStep / largest;
    return dq;
  }

  /// Runs one attempt from `start`; returns the best configuration reached and its evaluation.
  JointVector run(const JointVector& start, Evaluation* best, int* iterations) const {
    const JointVector& lower = model_.limits().lower;
    const JointVector& upper = model_.limits().upper;
    JointVector q = model_.clamp_to_limits(start);
    Evaluation current = evaluate(q);
    double damping = options_.damping;
    double null_scale = 1.0;
    double cost_at_checkpoint = current.cost;
    for (int it = 0; it < options_.max_iterations && !converged(current); ++it) {
      ++*iterations;
      Eigen::Matrix<bool, 7, 1> frozen = Eigen::Matrix<bool, 7, 1>::Constant(false);
      JointVector dq = step(q, current, damping, null_scale, frozen);
      // Active set: a joint at a limit that the step pushes further out is frozen and the step recomputed, so
      // the other joints do the work instead of the clamp silently discarding part of it.
      bool any_frozen = false;
      for (int i = 0; i < 7; ++i) {
        frozen[i] = (q[i] + dq[i] > upper[i] && q[i] >= upper[i] - kAtLimit) ||
                    (q[i] + dq[i] < lower[i] && q[i] <= lower[i] + kAtLimit);
        any_frozen = any_frozen || frozen[i];
      }
      if (any_frozen) dq = step(q, current, damping, null_scale, frozen);

      const JointVector candidate = model_.clamp_to_limits(q + dq);
      const Evaluation next = evaluate(candidate);
      if (next.cost < current.cost || converged(next)) {
        q = candidate;
        current = next;
        damping = std::max(options_.damping, 0.5 * damping);
        null_scale = std::min(1.0, 2.0 * null_scale);
      } else {
        // Levenberg–Marquardt: a failed step means the linear model is not trusted this far; shorten it.
        damping *= 4.0;
        null_scale *= 0.25;
        if (damping > kMaxDamping) break;
      }
      // Stagnation: an attempt that has not halved its error over a window is in a local minimum (usually
      // against a limit); a restart elsewhere is a better use of the budget.
      if ((it + 1) % kStagnationWindow == 0) {
        if (current.cost > kStagnationRatio * cost_at_checkpoint) break;
        cost_at_checkpoint = current.cost;
      }
    }
    *best = current;
    return q;
  }

 private:
  const PandaModel& model_;
  Eigen::Vector3d target_position_;
  Eigen::Matrix3d target_rotation_;
  IkOptions options_;
  JointVector posture_;
};

bool at_a_limit(const PandaModel& model, const JointVector& q) {
  constexpr double kEps = 1e-6;
  for (int i = 0; i < 7; ++i) {
    if (q[i] <= model.limits().lower[i] + kEps || q[i] >= model.limits().upper[i] - kEps) return true;
  }
  return false;
}

}  // namespace

IkResult solve_ik(const PandaModel& model, const Eigen::Isometry3d& target_end_effector, const JointVector& seed,
                  const IkOptions& options) {
  const Solver solver(model, target_end_effector, options);
  IkResult result;

  const double distance = (target_end_effector.translation() - PandaModel::shoulder_position()).norm();
  if (distance > PandaModel::max_reach() + options.position_tolerance) {
    result.status = IkStatus::kUnreachable;
    result.joints = model.clamp_to_limits(seed);
    const Evaluation at_seed = solver.evaluate(result.joints);
    result.position_error = at_seed.position_error;
    result.orientation_error = at_seed.orientation_error;
    char message[160];
    std::snprintf(message, sizeof(message), "target is %.3f m from the shoulder; the arm reaches at most %.3f m",
                  distance, PandaModel::max_reach());
    result.message = message;
    return result;
  }

  // Attempts: the caller's seed, then the posture (home facing the target), then random configurations.
  std::vector<JointVector> starts{model.clamp_to_limits(seed)};
  if ((solver.posture() - starts.front()).cwiseAbs().maxCoeff() > 1e-3) starts.push_back(solver.posture());
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int r = 0; r < options.restarts; ++r) {
    JointVector q;
    for (int i = 0; i < 7; ++i) {
      q[i] = model.limits().lower[i] + unit(rng) * (model.limits().upper[i] - model.limits().lower[i]);
    }
    // Every other restart keeps joint 1 near the target heading; the rest leave it free, which finds the
    // "over the shoulder" solutions for targets behind or beside the base.
    if (r % 2 == 0) q[0] = solver.posture()[0] + (unit(rng) - 0.5);
    starts.push_back(model.clamp_to_limits(q));
  }

  Evaluation best;
  best.cost = std::numeric_limits<double>::infinity();
  JointVector best_q = starts.front();
  int attempts = 0;
  for (const JointVector& start : starts) {
    ++attempts;
    Evaluation reached;
    const JointVector q = solver.run(start, &reached, &result.iterations);
    if (reached.cost < best.cost) {
      best = reached;
      best_q = q;
    }
    if (solver.converged(reached)) {
      best = reached;
      best_q = q;
      break;
    }
  }

  result.joints = best_q;
  result.position_error = best.position_error;
  result.orientation_error = best.orientation_error;
  if (solver.converged(best)) {
    result.status = IkStatus::kSuccess;
    return result;
  }
  result.status = at_a_limit(model, best_q) ? IkStatus::kJointLimits : IkStatus::kNoConvergence;
  char message[200];
  std::snprintf(message, sizeof(message),
                "no solution within tolerance: best position error %.4f m, orientation error %.4f rad after %d "
                "iterations over %d attempts",
                best.position_error, best.orientation_error, result.iterations, attempts);
  result.message = message;
  if (result.status == IkStatus::kJointLimits) result.message += " (joints pinned at their limits)";
  return result;
}

}  // namespace stap::motion
