#pragma once

/// @file
/// Numerical inverse kinematics for the end-effector pose of PandaModel: damped least squares with joint-limit
/// clamping, a null-space pull toward a posture, and random restarts.

#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "stap_motion/panda_model.hpp"

namespace stap::motion {

struct IkOptions {
  /// Iterations per attempt (each attempt = the seed, then home, then random restarts).
  int max_iterations = 200;
  /// Success: ‖position error‖ ≤ this (metres) and orientation error ≤ orientation_tolerance (rad).
  double position_tolerance = 1e-4;
  double orientation_tolerance = 1e-3;
  /// Minimum damping λ of (J Jᵀ + λ² I); the solver raises it while steps fail to reduce the error.
  double damping = 1e-2;
  /// Gain of the null-space step toward the posture (home, with joint 1 turned to atan2(y, x) of the target).
  double nullspace_gain = 0.5;
  /// Extra attempts from random configurations after the seed and home fail.
  int restarts = 4;
  /// Seed of the restart generator (results are deterministic for a given seed).
  uint64_t seed = 0;
  /// Metres per radian weighting orientation against position in the least-squares step.
  double orientation_weight = 0.3;
};

enum class IkStatus {
  kSuccess,        ///< within both tolerances
  kUnreachable,    ///< the target is farther from the shoulder than the arm can stretch
  kJointLimits,    ///< no convergence, and the best attempt ended with joints pinned at their limits
  kNoConvergence,  ///< no convergence within the iteration budget
};

/// "success", "unreachable", "joint_limits", "no_convergence".
const char* to_string(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::kNoConvergence;
  /// The solution, or the best configuration found (always within limits).
  JointVector joints = JointVector::Zero();
  /// Errors of `joints` with respect to the target: metres and radians.
  double position_error = 0.0;
  double orientation_error = 0.0;
  /// Iterations used over all attempts.
  int iterations = 0;
  /// Empty on success; otherwise says why and how far (errors, distance vs reach).
  std::string message;

  bool ok() const { return status == IkStatus::kSuccess; }
};

/// Joint angles placing the end effector at `target_end_effector` (world frame, operational point
/// convention of PandaModel). Never throws on unreachable targets: the status and message say what failed.
/// Preconditions: `seed` finite (it is clamped into the limits); target rotation orthonormal.
///
/// Method: Levenberg–Marquardt-damped least squares on [position; orientation_weight · rotation error] with
/// an active set for joints pinned at a limit, a bounded null-space pull toward the posture (off within 20×
/// the tolerances, so the last steps converge quadratically), and attempts from the seed, the posture and
/// `restarts` random configurations, each abandoned when its error stops shrinking. Cost: ~0.1 µs per FK,
/// ~1 µs per iteration; see bench/bench_kinematics.cpp.
///
/// Top-down yaw: with the gripper pointing down, yaw ≈ joint 1 − joint 7, and joint 7 is limited to
/// ±2.8973 (the reference URDF gives it ±20.9, so its arm never meets this). Yaws more than ~2.9 rad from
/// the target's heading atan2(y, x) may have no solution; the pads are symmetric, so callers should use
/// whichever of yaw and yaw + π is closer to the heading.
IkResult solve_ik(const PandaModel& model, const Eigen::Isometry3d& target_end_effector, const JointVector& seed,
                  const IkOptions& options = {});

}  // namespace stap::motion
