#include "stap_motion/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stap_core/errors.hpp"

namespace stap::motion {

JointTrajectory time_parameterize(const std::vector<JointVector>& path, const JointVector& max_velocity,
                                  const JointVector& max_acceleration) {
  if (path.empty()) throw InvalidArgumentError("time_parameterize: the path is empty");
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!path[i].allFinite()) {
      throw InvalidArgumentError("time_parameterize: waypoint " + std::to_string(i) + " is not finite");
    }
  }
  for (int j = 0; j < 7; ++j) {
    if (!(max_velocity[j] > 0.0) || !std::isfinite(max_velocity[j]) || !(max_acceleration[j] > 0.0) ||
        !std::isfinite(max_acceleration[j])) {
      throw InvalidArgumentError("time_parameterize: the limits of joint " + std::to_string(j + 1) +
                                 " must be positive and finite");
    }
  }
  JointTrajectory trajectory;
  trajectory.waypoints_ = path;
  trajectory.times_.push_back(0.0);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const JointVector delta = path[i + 1] - path[i];
    double rate = std::numeric_limits<double>::infinity();
    double accel = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 7; ++j) {
      const double d = std::abs(delta[j]);
      if (d <= 0.0) continue;
      rate = std::min(rate, max_velocity[j] / d);
      accel = std::min(accel, max_acceleration[j] / d);
    }
    JointTrajectory::Segment segment;
    if (std::isfinite(rate)) {
      // Distance 1 in s: accelerate to `rate` over rate/accel (covering rate²/(2 accel)), cruise, decelerate.
      if (rate * rate / accel >= 1.0) {
        segment.accel_time = std::sqrt(1.0 / accel);
        segment.peak_rate = accel * segment.accel_time;
        segment.cruise_time = 0.0;
      } else {
        segment.accel_time = rate / accel;
        segment.peak_rate = rate;
        segment.cruise_time = (1.0 - rate * rate / accel) / rate;
      }
      segment.acceleration = accel;
    }
    trajectory.segments_.push_back(segment);
    trajectory.times_.push_back(trajectory.times_.back() + 2.0 * segment.accel_time + segment.cruise_time);
  }
  return trajectory;
}

TrajectoryPoint JointTrajectory::sample(double t) const {
  TrajectoryPoint point;
  const double duration = this->duration();
  t = std::clamp(t, 0.0, duration);
  point.time = t;
  if (segments_.empty()) {
    point.position = waypoints_.front();
    return point;
  }
  // The segment containing t (the last one whose start is ≤ t).
  std::size_t i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  i = std::min(i == 0 ? 0 : i - 1, segments_.size() - 1);
  const Segment& seg = segments_[i];
  const double tau = t - times_[i];
  const double total = 2.0 * seg.accel_time + seg.cruise_time;
  double s = 0.0, ds = 0.0, dds = 0.0;
  if (total > 0.0) {
    if (tau < seg.accel_time) {
      s = 0.5 * seg.acceleration * tau * tau;
      ds = seg.acceleration * tau;
      dds = seg.acceleration;
    } else if (tau < seg.accel_time + seg.cruise_time) {
      s = 0.5 * seg.acceleration * seg.accel_time * seg.accel_time + seg.peak_rate * (tau - seg.accel_time);
      ds = seg.peak_rate;
    } else {
      const double left = std::max(0.0, total - tau);
      s = 1.0 - 0.5 * seg.acceleration * left * left;
      ds = seg.acceleration * left;
      dds = left > 0.0 ? -seg.acceleration : 0.0;
    }
    s = std::clamp(s, 0.0, 1.0);
  } else {
    s = 1.0;
  }
  const JointVector delta = waypoints_[i + 1] - waypoints_[i];
  point.position = waypoints_[i] + s * delta;
  point.velocity = ds * delta;
  point.acceleration = dds * delta;
  return point;
}

std::vector<TrajectoryPoint> JointTrajectory::sample_uniform(double period) const {
  if (!(period > 0.0) || !std::isfinite(period)) {
    throw InvalidArgumentError("JointTrajectory::sample_uniform: the period must be positive and finite");
  }
  std::vector<TrajectoryPoint> points;
  const double duration = this->duration();
  const long count = static_cast<long>(std::floor(duration / period + 1e-9));
  points.reserve(static_cast<std::size_t>(count) + 2);
  for (long k = 0; k <= count; ++k) points.push_back(sample(static_cast<double>(k) * period));
  if (points.empty() || points.back().time < duration - 1e-12) points.push_back(sample(duration));
  return points;
}

}  // namespace stap::motion
