#pragma once

/// @file
/// What `<name>/plan_transit` does, without DDS: validate a PlanTransitRequest, convert it to the library's
/// types, plan with stap::motion::TransitPlanner, and fill the reply. The component (motion_server.hpp) only
/// binds this to the service; tests call it in-process.
///
/// Validation (stap::InvalidArgumentError naming the field, answered INVALID_ARGUMENT):
///   - start_joints and (for TRANSIT_GOAL_JOINTS) goal_joints: exactly 7 finite values within the Panda's joint
///     limits; goal_pose (TRANSIT_GOAL_POSE): finite, with a unit quaternion; an unknown goal_kind;
///   - scene.objects: at most max_objects, names non-empty and unique, a known kind, finite numbers, unit
///     rotation vectors… as sim_server checks them; boxes need positive sizes;
///   - attached_object: empty or a name of scene.objects, its pose finite with a unit quaternion;
///   - gripper_opening in [0, 0.1] m, planner "" or a known name, time_limit_s in [0, max_time_limit],
///     safety_margin in [0, 0.1] m, sample_period_s 0 or in [0.001, 10] s and at most max_samples samples.
/// Planning outcomes that are not errors (no IK, goal in collision, timeout, …) come back with status OK and
/// the outcome named in `outcome` / `outcome_message`.

#include <cstdint>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_interfaces/msg/Motion.h"
#include "stap_motion/panda_model.hpp"
#include "stap_motion/transit_planner.hpp"

namespace motion_server {

/// The component's parameters (named, with ranges; `planner.*` are the TransitPlanner's).
struct MotionServerConfig {
  /// Defaults of every query (a request overrides planner, time_limit and seed).
  stap::motion::TransitPlannerConfig planner;
  /// Clearance kept from the scene unless a request asks for another [m].
  double safety_margin = 0.01;
  /// Longest time limit a request may ask for [s].
  double max_time_limit = 30.0;
  /// Most scene objects a request may carry.
  int max_objects = 32;
  /// Most uniformly sampled trajectory points a reply may carry.
  int max_samples = 100000;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("planner", planner, "transit planner defaults");
    a.field("safety_margin", safety_margin, "default clearance from the scene [m]", Range{0.0, 0.1});
    a.field("max_time_limit", max_time_limit, "longest time limit a request may ask for [s]", Range{0.001, 600.0});
    a.field("max_objects", max_objects, "most scene objects per request", Range{1, 1000});
    a.field("max_samples", max_samples, "most sampled trajectory points per reply", Range{1, 10000000});
  }
};

/// Validates `request` and plans it. @throws stap::InvalidArgumentError (see the file comment).
stap::msg::PlanTransitReply plan_transit(const stap::msg::PlanTransitRequest& request, const MotionServerConfig& config,
                                         const stap::motion::PandaModel& model = {});

}  // namespace motion_server
