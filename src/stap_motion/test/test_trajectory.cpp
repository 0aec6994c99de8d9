// Time parameterisation: every joint within its velocity and acceleration limits, waypoints hit at rest at
// the reported times, the motion stays on the joint-space segments, and bad input is refused.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stap_core/errors.hpp"
#include "stap_motion/panda_model.hpp"
#include "stap_motion/trajectory.hpp"

namespace stap::motion {
namespace {

std::vector<JointVector> random_path(const PandaModel& model, int waypoints, std::mt19937_64& rng) {
  std::vector<JointVector> path;
  for (int w = 0; w < waypoints; ++w) {
    JointVector q;
    for (int j = 0; j < 7; ++j) {
      q[j] = std::uniform_real_distribution<double>(model.limits().lower[j], model.limits().upper[j])(rng);
    }
    // Some short hops too (triangular profiles).
    if (w > 0 && w % 3 == 0) q = path.back() + 0.01 * (q - path.back());
    path.push_back(q);
  }
  return path;
}

TEST(TimeParameterization, RespectsJointVelocityAndAccelerationLimits) {
  const PandaModel model;
  const JointLimits& limits = model.limits();
  std::mt19937_64 rng(4);
  for (double scale : {1.0, 0.3}) {
    for (int trial = 0; trial < 20; ++trial) {
      const auto path = random_path(model, 6, rng);
      const JointTrajectory traj =
          time_parameterize(path, scale * limits.max_velocity, scale * limits.max_acceleration);
      ASSERT_EQ(traj.times().size(), path.size());
      const double dt = 1e-3;
      TrajectoryPoint previous = traj.sample(0.0);
      bool some_joint_at_a_limit = false;
      for (double t = dt; t <= traj.duration() + 1e-12; t += dt) {
        const TrajectoryPoint p = traj.sample(t);
        for (int j = 0; j < 7; ++j) {
          const double v = scale * limits.max_velocity[j];
          const double a = scale * limits.max_acceleration[j];
          ASSERT_LE(std::abs(p.velocity[j]), v * (1 + 1e-9)) << "joint " << j << " t " << t;
          ASSERT_LE(std::abs(p.acceleration[j]), a * (1 + 1e-9)) << "joint " << j << " t " << t;
          some_joint_at_a_limit = some_joint_at_a_limit || std::abs(p.velocity[j]) > 0.99 * v;
          // Finite differences agree with the reported derivatives (velocity within one step's acceleration).
          const double fd = (p.position[j] - previous.position[j]) / dt;
          ASSERT_LE(std::abs(fd), v * (1 + 1e-6) + 1e-9) << "joint " << j << " t " << t;
          ASSERT_NEAR(fd, 0.5 * (p.velocity[j] + previous.velocity[j]), a * dt + 1e-9);
        }
        previous = p;
      }
      EXPECT_TRUE(some_joint_at_a_limit) << "long segments should reach some joint's velocity limit";
    }
  }
}

TEST(TimeParameterization, PassesEveryWaypointAtRestAndStaysOnTheSegments) {
  const PandaModel model;
  std::mt19937_64 rng(8);
  const auto path = random_path(model, 5, rng);
  const JointTrajectory traj = time_parameterize(path, model.limits().max_velocity, model.limits().max_acceleration);
  EXPECT_DOUBLE_EQ(traj.times().front(), 0.0);
  EXPECT_DOUBLE_EQ(traj.times().back(), traj.duration());
  for (std::size_t i = 0; i < path.size(); ++i) {
    const TrajectoryPoint p = traj.sample(traj.times()[i]);
    EXPECT_LT((p.position - path[i]).norm(), 1e-9) << "waypoint " << i;
    EXPECT_LT(p.velocity.norm(), 1e-9) << "waypoint " << i;
    if (i > 0) {
      EXPECT_GT(traj.times()[i], traj.times()[i - 1]);
    }
  }
  // Between waypoints i and i+1 the configuration is on the segment (collinear, in order).
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const JointVector d = path[i + 1] - path[i];
    double last_s = 0.0;
    for (int k = 1; k < 50; ++k) {
      const double t = traj.times()[i] + (traj.times()[i + 1] - traj.times()[i]) * k / 50.0;
      const JointVector q = traj.sample(t).position - path[i];
      const double s = q.dot(d) / d.squaredNorm();
      EXPECT_LT((q - s * d).norm(), 1e-9);
      EXPECT_GE(s, last_s - 1e-12);
      last_s = s;
    }
  }
  // The trapezoid is as fast as the limits allow: a single long move of joint 1 takes v/a + d/v.
  JointVector a = PandaModel::home(), b = a;
  b[0] += 2.0;
  const JointTrajectory one = time_parameterize({a, b}, model.limits().max_velocity, model.limits().max_acceleration);
  const double v = model.limits().max_velocity[0], acc = model.limits().max_acceleration[0];
  EXPECT_NEAR(one.duration(), v / acc + 2.0 / v, 1e-9);
  // A short one is a triangle: 2 sqrt(d/a).
  b[0] = a[0] + 0.01;
  const JointTrajectory hop = time_parameterize({a, b}, model.limits().max_velocity, model.limits().max_acceleration);
  EXPECT_NEAR(hop.duration(), 2.0 * std::sqrt(0.01 / acc), 1e-9);
}

TEST(TimeParameterization, HandlesRepeatsAndSamplingAndRefusesBadInput) {
  const PandaModel model;
  const JointVector q = PandaModel::home();
  const JointVector v = model.limits().max_velocity, a = model.limits().max_acceleration;
  const JointTrajectory still = time_parameterize({q}, v, a);
  EXPECT_DOUBLE_EQ(still.duration(), 0.0);
  EXPECT_EQ(still.sample(1.0).position, q);
  JointVector r = q;
  r[2] += 0.5;
  const JointTrajectory repeated = time_parameterize({q, q, r, r}, v, a);
  EXPECT_GT(repeated.duration(), 0.0);
  EXPECT_LT((repeated.sample(repeated.duration()).position - r).norm(), 1e-12);
  const auto samples = repeated.sample_uniform(0.01);
  EXPECT_DOUBLE_EQ(samples.front().time, 0.0);
  EXPECT_DOUBLE_EQ(samples.back().time, repeated.duration());
  EXPECT_THROW(repeated.sample_uniform(0.0), InvalidArgumentError);
  EXPECT_THROW(time_parameterize({}, v, a), InvalidArgumentError);
  JointVector nan = q;
  nan[3] = std::nan("");
  EXPECT_THROW(time_parameterize({q, nan}, v, a), InvalidArgumentError);
  JointVector zero = v;
  zero[4] = 0.0;
  EXPECT_THROW(time_parameterize({q, r}, zero, a), InvalidArgumentError);
}

}  // namespace
}  // namespace stap::motion
