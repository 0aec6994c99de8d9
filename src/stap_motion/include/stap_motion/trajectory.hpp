#pragma once

/// @file
/// Time parameterisation of piecewise-linear joint paths.
///
/// Each segment of the path is traversed rest to rest along the straight joint-space line with a trapezoidal
/// profile of its path parameter s ∈ [0, 1]: joint j moves by Δq_j · s(t), so every joint starts and stops
/// together and the arm stays on the checked line. The profile's peak rate and acceleration are the largest
/// that keep every joint within its velocity and acceleration limit (times the scale factors):
///   ṡ_max = min_j v_j / |Δq_j|,  s̈_max = min_j a_j / |Δq_j|;
/// a segment too short to reach ṡ_max gets a triangular profile. Stopping at every waypoint is what keeps the
/// motion exactly on the collision-checked segments; shortcutting leaves few of them.

#include <vector>

#include "stap_motion/panda_model.hpp"

namespace stap::motion {

/// A trajectory sample: time from the start [s], joint positions [rad], velocities [rad/s], accelerations
/// [rad/s²].
struct TrajectoryPoint {
  double time = 0.0;
  JointVector position = JointVector::Zero();
  JointVector velocity = JointVector::Zero();
  JointVector acceleration = JointVector::Zero();
};

class JointTrajectory {
 public:
  /// An empty trajectory (no waypoints, duration 0).
  JointTrajectory() = default;

  /// The path's waypoints and the times at which the trajectory passes them (at rest): times()[0] = 0 and
  /// times().back() = duration().
  const std::vector<JointVector>& waypoints() const { return waypoints_; }
  const std::vector<double>& times() const { return times_; }
  double duration() const { return times_.empty() ? 0.0 : times_.back(); }
  bool empty() const { return waypoints_.empty(); }

  /// The state at time `t`, clamped to [0, duration()]. Precondition: !empty().
  TrajectoryPoint sample(double t) const;

  /// Samples every `period` seconds from 0, plus the final point. Precondition: period > 0.
  std::vector<TrajectoryPoint> sample_uniform(double period) const;

 private:
  friend JointTrajectory time_parameterize(const std::vector<JointVector>&, const JointVector&, const JointVector&);

  struct Segment {
    double accel_time = 0.0;   // duration of the acceleration (and of the deceleration) phase
    double cruise_time = 0.0;  // duration at peak rate
    double peak_rate = 0.0;    // ṡ at cruise
    double acceleration = 0.0; // s̈ while accelerating
  };
  std::vector<JointVector> waypoints_;
  std::vector<double> times_;
  std::vector<Segment> segments_;
};

/// Rest-to-rest trapezoidal timing of `path` (see the file comment) within the per-joint limits.
/// Repeated waypoints are kept and take no time.
/// @throws stap::InvalidArgumentError if the path is empty, a waypoint is not finite, or a limit is not
///         positive and finite.
JointTrajectory time_parameterize(const std::vector<JointVector>& path, const JointVector& max_velocity,
                                  const JointVector& max_acceleration);

}  // namespace stap::motion
