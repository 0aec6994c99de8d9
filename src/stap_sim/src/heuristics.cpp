#include "stap_sim/heuristics.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "stap_core/errors.hpp"
#include "stap_sim/action_scaling.hpp"
#include "stap_sim/scene.hpp"

namespace stap::sim {
namespace {

const SceneObject& find(const WorldSnapshot& state, const std::string& name) {
  const SceneObject* o = state.find_object(name);
  if (o == nullptr) throw NotFoundError("no object called '" + name + "' in the scene");
  return *o;
}

double half_diagonal(const SceneObject& o) {
  const LocalExtents e = local_extents(o);
  return 0.5 * std::hypot(e.max.x() - e.min.x(), e.max.y() - e.min.y());
}

double hook_length_x(const SceneObject& hook) {
  const double handle = hook.state.handle_length > 0 ? hook.state.handle_length : kHookHandleLength;
  return handle + kHookRadius;
}

/// Lowest world z of an object's extents at a pose.
double bottom_z(const SceneObject& o, const Pose& pose) {
  const LocalExtents e = local_extents(o);
  double lowest = 1e9;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? e.max.x() : e.min.x(), (c & 2) ? e.max.y() : e.min.y(),
                                 (c & 4) ? e.max.z() : e.min.z());
    lowest = std::min(lowest, (pose.position + pose.orientation * corner).z());
  }
  return lowest;
}

Action clamp_action(Action a) {
  for (double& v : a) v = std::clamp(v, -1.0, 1.0);
  return a;
}

}  // namespace

Action heuristic_action(Skill skill, const WorldSnapshot& state, const std::vector<std::string>& arguments,
                        std::mt19937_64& rng) {
  const int n = static_cast<int>(arguments.size());
  if (n < min_arguments(skill) || n > max_arguments(skill)) {
    throw InvalidArgumentError(std::string(to_string(skill)) + " takes " + std::to_string(min_arguments(skill)) +
                               (max_arguments(skill) != min_arguments(skill)
                                    ? " or " + std::to_string(max_arguments(skill))
                                    : std::string()) +
                               " arguments, got " + std::to_string(n));
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::array<double, 4> p{};
  switch (skill) {
    case Skill::kPick: {
      const SceneObject& obj = find(state, arguments[0]);
      if (obj.kind == ObjectKind::kHook) {
        // Handle with probability 0.38 / 0.58 (its share of the hook's length), else the head.
        const double handle = obj.state.handle_length > 0 ? obj.state.handle_length : kHookHandleLength;
        const double head = obj.state.head_length > 0 ? obj.state.head_length : kHookHeadLength;
        const double side = obj.state.handle_y > 0 ? -1.0 : 1.0;
        const double x_min = -(handle + kHookRadius) / 2;
        const double joint_x = x_min + handle;
        const double handle_y = side * (-(head + kHookRadius) / 2 + kHookRadius);
        if (unit(rng) < handle / (handle + head)) {
          // Stay a pad half-width clear of the handle's end and of the head.
          const double lo = x_min + 0.02, hi = joint_x - 0.05;
          p = {lo + unit(rng) * (hi - lo), handle_y, 0.0, 0.0};
        } else {
          const double lo = handle_y + side * 0.05, hi = handle_y + side * (head - 0.02);
          p = {joint_x, std::min(lo, hi) + unit(rng) * std::abs(hi - lo), 0.0, M_PI / 2};
        }
      } else {
        p = {0.0, 0.0, 0.0, 0.0};
      }
      break;
    }
    case Skill::kPlace: {
      const SceneObject& obj = find(state, arguments[0]);
      find(state, arguments[1]);
      // z: end-effector height above the target top at which the held object's bottom meets the surface.
      double hang = 0.5 * (obj.kind == ObjectKind::kBox ? obj.state.box_size.z() : 2 * kHookRadius);
      if (state.held_object == obj.name) hang = state.end_effector.position.z() - bottom_z(obj, obj.state.pose);
      p = {0.0, 0.0, std::clamp(hang, 0.0, 0.1), 0.0};
      break;
    }
    case Skill::kPull:
    case Skill::kPush: {
      const SceneObject& target = find(state, arguments[0]);
      const SceneObject& hook = find(state, arguments[1]);
      const double r_target = target.state.pose.position.head<2>().norm();
      const double hook_x = hook_length_x(hook);
      const double diag = half_diagonal(target);
      if (skill == Skill::kPull) {
        // θ = π/8 (reference) slants the head so that the pull drags the target into the corner between head
        // and handle. The reference's r_reach = −(0.5·hook_x − 2r − half-diagonal) with y = 0 would lower the
        // handle onto the target at that angle, so we choose (r_reach, y) that put the target 1 cm clear of
        // both the head and the handle, in the hook's frame, and rotate that into the polar frame.
        const double theta = M_PI / 8;
        const double handle = hook.state.handle_length > 0 ? hook.state.handle_length : kHookHandleLength;
        const double head = hook.state.head_length > 0 ? hook.state.head_length : kHookHeadLength;
        const double side = hook.state.handle_y > 0 ? -1.0 : 1.0;
        const double joint_x = -(handle + kHookRadius) / 2 + handle;
        const double handle_y = side * (-(head + kHookRadius) / 2 + kHookRadius);
        const Eigen::Vector2d in_hook(joint_x - kHookRadius - diag - 0.01,
                                      handle_y + side * (kHookRadius + diag + 0.01));
        const Eigen::Vector2d polar = Eigen::Rotation2Dd(theta) * in_hook;  // target − hook origin
        p = {-polar.x(), std::clamp(0.55 - r_target, -0.4, -0.1), -polar.y(), theta};
        (void)hook_x;
      } else {
        // Reference r_reach = −0.5·hook_x − 2r − half-diagonal. θ = 0 rather than the reference's π/8: with
        // the head slanted that way a push drags the target along the head toward its free end (≈ 0.4 m of
        // slide per metre pushed) and it slips off before reaching the rack.
        const double r_reach = -0.5 * hook_x - 2 * kHookRadius - diag;
        // The head's front starts this far behind the target's back; the target then travels r_push − gap.
        const double gap = -(r_reach + 0.5 * hook_x) - diag;
        double r_push = 0.25;
        if (n == 3) {
          const SceneObject& rack = find(state, arguments[2]);
          const Eigen::Vector2d u = target.state.pose.position.head<2>().normalized();
          const double d = (rack.state.pose.position.head<2>() - target.state.pose.position.head<2>()).dot(u);
          r_push = d + gap;
        }
        p = {r_reach, std::clamp(r_push, 0.1, 0.4), 0.0, 0.0};
      }
      break;
    }
  }
  return clamp_action(normalize_action(skill, p));
}

Action sample_action(Skill skill, const WorldSnapshot& state, const std::vector<std::string>& arguments,
                     std::mt19937_64& rng, const HeuristicSamplerOptions& options) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (unit(rng) < options.heuristic_probability) {
    Action a = heuristic_action(skill, state, arguments, rng);
    std::normal_distribution<double> noise(0.0, options.noise_stddev);
    for (double& v : a) v += noise(rng);
    return clamp_action(a);
  }
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  return {uniform(rng), uniform(rng), uniform(rng), uniform(rng)};
}

}  // namespace stap::sim
