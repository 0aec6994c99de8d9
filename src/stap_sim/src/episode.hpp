#pragma once

// Internal: one primitive execution on a World — arm motions (free-space, Cartesian), the grasp, settling
// and the reference's checks. The primitives (primitives.cpp) are written as straight sequences of these.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stap_sim/free_space_motion.hpp"
#include "stap_sim/primitive.hpp"
#include "world.hpp"

namespace stap::sim::detail {

/// Checks applied at every step of a motion, on top of the jam and blow-up checks that always apply.
struct MotionChecks {
  /// Objects whose contact with the hand or the held object aborts the motion (approach collision checks).
  std::vector<bool> collision_watch;
  /// Stop (without failing) once the held object presses on anything with more than guard_force.
  bool guard_held = false;
  /// The object the fingers are opening away from (−1: none). While held it is attached to the hand, so the
  /// pads may sit inside its surface; that overlap is the grip being let go, never a jam.
  int releasing = -1;
};

class Episode {
 public:
  Episode(World& world, const WorldSnapshot& start, FreeSpacePlanner& planner);

  World& world() { return world_; }
  const SimulationConfig& config() const { return config_; }

  // ---- failure bookkeeping ----
  bool failed() const { return failure_ != FailureReason::kNone; }
  /// Records the first failure and returns false (so callers can `return fail(...)`).
  bool fail(FailureReason reason, std::string message, bool truncated = true);
  FailureReason failure() const { return failure_; }
  const std::string& message() const { return message_; }
  bool truncated() const { return truncated_; }

  // ---- state ----
  const motion::JointVector& joints() const { return joints_; }
  Eigen::Isometry3d end_effector() const;
  Pose pose(int object) const { return world_.object_pose(object); }
  const Pose& initial_pose(int object) const { return initial_[object]; }
  /// Held object's pose in the end-effector frame (valid while holding).
  const Eigen::Isometry3d& grasp() const { return grasp_; }
  const std::string& name(int object) const { return world_.object(object).spec.name; }

  // ---- motions (each returns false after recording a failure) ----
  /// True when `target` has an IK solution (the solution seeds the next free_move).
  bool reachable(const Eigen::Isometry3d& target);
  /// IK to `target`, a collision-checked free-space path from the planner, executed at hand/joint speed.
  bool free_move(const Eigen::Isometry3d& target, const std::string& what);
  /// Straight Cartesian line to `target` with a minimum-jerk profile of peak speed `peak_speed`.
  /// `guarded` (if given) is set when a guard stopped it early.
  bool linear_move(const Eigen::Isometry3d& target, double peak_speed, const MotionChecks& checks,
                   const std::string& what, bool* guarded = nullptr);
  /// Closes the pads until each touches `object`; attaches it when both touch with inward normals.
  bool grasp_object(int object);
  /// Detaches whatever is held and opens the pads.
  bool release();
  /// Steps with the arm still until every loose object is at rest, up to `timeout` seconds.
  void settle(double timeout);

  // ---- reference checks ----
  /// Fails with kObjectMoved if a watched object moved ≥ moved_distance or ≥ moved_angle since the start.
  bool check_not_moved(const std::vector<bool>& watch);
  bool in_workspace(const Eigen::Vector3d& position) const;
  bool upright(int object) const;

  /// The snapshot of the world now.
  WorldSnapshot snapshot(const WorldSnapshot& start) const;

 private:
  bool run_trajectory(const std::vector<motion::JointVector>& path, const MotionChecks& checks,
                      const std::string& what, bool* guarded);
  bool check_step(const MotionChecks& checks, const std::string& what, bool* guard_hit);
  bool cartesian_path(const Eigen::Isometry3d& target, double peak_speed, std::vector<motion::JointVector>* path);
  bool track(const Eigen::Isometry3d& target, int iterations, motion::JointVector* joints, double* position_error,
             double* orientation_error) const;

  World& world_;
  const SimulationConfig& config_;
  const motion::PandaModel& model_;
  FreeSpacePlanner& planner_;
  motion::JointVector joints_;
  std::array<double, 2> pad_travel_{};
  std::vector<Pose> initial_;
  Eigen::Isometry3d grasp_ = Eigen::Isometry3d::Identity();
  motion::JointVector ik_seed_;
  bool have_ik_seed_ = false;
  Eigen::Isometry3d ik_seed_target_ = Eigen::Isometry3d::Identity();

  FailureReason failure_ = FailureReason::kNone;
  std::string message_;
  bool truncated_ = false;
};

/// Minimum-jerk profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on [0, 1]; its peak slope is 1.875.
double minimum_jerk(double tau);

}  // namespace stap::sim::detail
