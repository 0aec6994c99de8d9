// Timing of the kinematics the simulator calls in its inner loops: forward kinematics, the Jacobian, and IK
// to random reachable poses from the home seed (the simulator's usual case) and from a nearby seed
// (tracking a trajectory). Run: install/stap_motion/lib/stap_motion/bench_kinematics

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "stap_motion/inverse_kinematics.hpp"
#include "stap_motion/panda_model.hpp"

namespace {

using stap::motion::JointVector;
using stap::motion::PandaModel;

std::vector<JointVector> random_configurations(const PandaModel& model, int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<JointVector> configurations;
  for (int n = 0; n < count; ++n) {
    JointVector q;
    for (int i = 0; i < 7; ++i) {
      q[i] = model.limits().lower[i] + unit(rng) * (model.limits().upper[i] - model.limits().lower[i]);
    }
    configurations.push_back(q);
  }
  return configurations;
}

void BM_EndEffectorPose(benchmark::State& state) {
  const PandaModel model;
  const auto configurations = random_configurations(model, 256, 1);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.end_effector_pose(configurations[i++ % configurations.size()]));
  }
}
BENCHMARK(BM_EndEffectorPose);

void BM_LinkPoses(benchmark::State& state) {
  const PandaModel model;
  const auto configurations = random_configurations(model, 256, 2);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.link_poses(configurations[i++ % configurations.size()]));
  }
}
BENCHMARK(BM_LinkPoses);

void BM_Jacobian(benchmark::State& state) {
  const PandaModel model;
  const auto configurations = random_configurations(model, 256, 3);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.jacobian(configurations[i++ % configurations.size()]));
  }
}
BENCHMARK(BM_Jacobian);

void BM_IkFromHome(benchmark::State& state) {
  const PandaModel model;
  const auto configurations = random_configurations(model, 256, 4);
  std::vector<Eigen::Isometry3d> targets;
  for (const auto& q : configurations) targets.push_back(model.end_effector_pose(q));
  std::size_t i = 0;
  int failures = 0;
  for (auto _ : state) {
    const auto result = stap::motion::solve_ik(model, targets[i++ % targets.size()], PandaModel::home());
    failures += result.ok() ? 0 : 1;
    benchmark::DoNotOptimize(result);
  }
  state.counters["failure_rate"] = benchmark::Counter(failures, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_IkFromHome)->Unit(benchmark::kMicrosecond);

void BM_IkTopDownFromHome(benchmark::State& state) {
  // The primitives' typical query: a top-down pose over the table's workspace.
  const PandaModel model;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(0.4, 0.7), y(-0.3, 0.3), z(0.02, 0.4), yaw(-M_PI, M_PI);
  std::vector<Eigen::Isometry3d> targets;
  for (int n = 0; n < 256; ++n) {
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() << x(rng), y(rng), z(rng);
    target.linear() = (Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())).toRotationMatrix();
    targets.push_back(target);
  }
  std::size_t i = 0;
  int failures = 0;
  for (auto _ : state) {
    const auto result = stap::motion::solve_ik(model, targets[i++ % targets.size()], PandaModel::home());
    failures += result.ok() ? 0 : 1;
    benchmark::DoNotOptimize(result);
  }
  state.counters["failure_rate"] = benchmark::Counter(failures, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_IkTopDownFromHome)->Unit(benchmark::kMicrosecond);

void BM_IkNearbySeed(benchmark::State& state) {
  // Tracking: the target is 1 cm and 0.02 rad away from the seed's pose.
  const PandaModel model;
  const auto configurations = random_configurations(model, 256, 6);
  std::vector<Eigen::Isometry3d> targets;
  for (const auto& q : configurations) {
    Eigen::Isometry3d target = model.end_effector_pose(q);
    target.translation() += Eigen::Vector3d(0.01, 0.0, 0.0);
    target.linear() = target.linear() * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    targets.push_back(target);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % targets.size();
    benchmark::DoNotOptimize(stap::motion::solve_ik(model, targets[k], configurations[k]));
  }
}
BENCHMARK(BM_IkNearbySeed)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
