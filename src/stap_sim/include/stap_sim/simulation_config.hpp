#pragma once

/// @file
/// Every tunable of the ODE cell as one plain struct with defaults (DESIGN §7). The defaults are the HEAD
/// reference rules (stap_reference.md §1–3) with the ODE settings that ode_notes.md measured to work;
/// `paper_era()` switches to the paper-era commit's values (stap_reference.md §9).

#include <string>
#include <vector>

#include "stap_core/config.hpp"

namespace stap::sim {

/// Which box-size table the scene builders use (reference §1.3). The simulator itself reads sizes from each
/// object's state, so this only affects `default_box_size` and the canonical scenes.
inline constexpr const char* kBoxSizesHead = "head";
inline constexpr const char* kBoxSizesPaper = "paper";

struct SimulationConfig {
  // ---- physics -------------------------------------------------------------------------------------------
  /// Physics step [s]. 1/120 s: ode_notes validated it for every primitive at half the cost of 1/240 s, and
  /// bench/heuristic_success_rates.cpp shows the same heuristic success rates at both (see README of stap_sim).
  double time_step = 1.0 / 120.0;
  /// dWorldQuickStep iterations; 20 was enough in ode_notes (50 changed no outcome, +12–40 % cost).
  int solver_iterations = 20;
  /// Gravity along world z [m/s²] (reference base.py: −9.8).
  double gravity = -9.8;
  /// Coulomb coefficient of the objects (PyBullet default 0.5) and of the table (iprl_table.urdf: 1.0).
  /// A pair uses the geometric mean, so table–object contacts get 0.71.
  double friction_object = 0.5;
  double friction_table = 1.0;
  /// Coefficient of the gripper pads and arm links against objects (only matters before a grasp latches).
  double friction_robot = 0.5;
  double world_erp = 0.2;
  double world_cfm = 1e-6;
  double contact_soft_erp = 0.2;
  double contact_soft_cfm = 1e-5;
  /// Allowed interpenetration [m] and the cap on ERP's correcting velocity [m/s].
  double surface_layer = 0.001;
  double max_correcting_velocity = 1.0;
  int max_contacts_per_pair = 8;
  /// Auto-disable of resting objects (never of robot bodies: ode_notes P4).
  double auto_disable_linear = 0.005;
  double auto_disable_angular = 0.02;
  int auto_disable_samples = 5;
  int auto_disable_steps = 20;
  /// Broad phase: "simple" was fastest at this scene size (ode_notes variants), then "quadtree", "hash".
  std::string space = "simple";
  /// Skip geom pairs whose bodies are all asleep (≈17 % faster, but a body woken this step free-falls once
  /// by up to 0.5 mm at 1/120 s: ode_notes P6). Off by default.
  bool skip_sleeping_pairs = false;

  // ---- robot motion ----------------------------------------------------------------------------------------
  /// Peak Cartesian hand speed of transit, approach and lift segments [m/s] (1 m/s held every grasp in ode_notes).
  double hand_speed = 1.0;
  /// Peak joint speed of free-space (joint-interpolated) moves [rad/s].
  double joint_speed = 2.5;
  /// Peak hook speed while pulling or pushing [m/s] (ode_notes: ≤ 0.6 m/s safe, 1 m/s tips boxes over).
  double drag_speed = 0.5;
  /// Compliant drag: while Pull and Push drag the target (and while Push retreats), the hook follows the hand
  /// through a spring-damper of this stiffness [N/m] and damping [N·s/m], its weight compensated, instead of
  /// rigidly. The reference drags with soft operational-space gains (kp, kv) = (49, 14) on an arm of a few kg
  /// effective mass, i.e. about 150 N/m and 35 N·s/m; a rigid drag (stiffness 0) pushes on with unbounded force
  /// when the target meets the rack and turns it. Rotational rows get the same numbers in N·m/rad.
  double drag_stiffness = 150.0;
  double drag_damping = 35.0;
  /// Pad speeds [m/s] while closing (slow enough that a pad penetrates ≤ 1 mm per step) and opening.
  double finger_close_speed = 0.1;
  double finger_open_speed = 0.3;
  /// Arm links (1..7) that get collision geoms; the hand and pads always do. Links 1–4 stay ≥ 0.2 m above and behind anything
  /// on the table for every pose the primitives command, so they only cost time (ode_notes: ~2 µs/step).
  std::vector<int> collision_links = {5, 6, 7};
  /// Height of every pre- and post-pose [m] (reference: max lift height 0.4).
  double pre_pose_height = 0.4;
  /// Height of the hook frame while pulling and pushing [m] (reference PULL/PUSH_HEIGHT 0.03).
  double hook_drag_height = 0.03;
  /// Lowest point of the pads kept this far above the table top when a pick would command them lower [m]:
  /// the reference arm stalls on the table, a kinematic arm would pass through it.
  double min_pad_clearance = 0.002;
  /// Maximum IK position error [m] and orientation error [rad] accepted along a commanded path.
  double ik_position_tolerance = 1e-3;
  double ik_orientation_tolerance = 1e-2;
  /// Spacing of collision checks along a free-space path, in end-effector travel [m].
  double path_check_resolution = 0.02;
  /// Free-space moves between pre-poses: "ompl" plans around obstacles when the straight joint-space line is
  /// blocked (TransitFreeSpacePlanner); "straight_line" fails the primitive then (StraightLineJointPlanner).
  std::string free_space_planner = "ompl";
  /// Budget of one transit query: collision checks (deterministic) and wall time (a safety net) [s].
  int transit_max_checks = 200000;
  double transit_time_limit = 5.0;

  // ---- contact limits ------------------------------------------------------------------------------------
  /// A robot or held-object contact above this normal force [N] or depth [m] aborts the motion as jammed.
  double jam_force = 500.0;
  double jam_depth = 0.01;
  /// A descent with a held object stops (as the reference controller stalls) once the object presses on
  /// anything with more than this normal force [N].
  double guard_force = 5.0;

  // ---- settling ------------------------------------------------------------------------------------------
  /// An object is at rest below these speeds for `settle_steps` consecutive steps (or when asleep).
  double settle_linear = 0.005;
  double settle_angular = 0.05;
  int settle_steps = 3;
  /// Longest wait for rest after a primitive and at reset [s] (reference: 3 s and 1 s).
  double settle_timeout = 3.0;
  double reset_settle_timeout = 1.0;

  // ---- success rules (reference §1.2, §3) ----------------------------------------------------------------
  double workspace_x_min = 0.40;
  double workspace_radius = 0.70;
  /// "Above" tolerance: HEAD 0.05, paper era 0.01.
  double aabb_epsilon = 0.05;
  double min_pull_distance = 0.01;
  double min_push_distance = 0.01;
  /// A non-argument object moved by this much [m] or this angle [rad] (5°) fails the primitive.
  double moved_distance = 0.05;
  double moved_angle = 0.087266462599716474;
  /// Upright: object z axis · world z ≥ this.
  double upright_cos = 0.99;
  /// Grasp: pad contact normals within this cosine of the pads' closing directions (≈ 10°).
  double grasp_normal_cos = 0.98;
  /// Place: the held object must be within this distance of the target before release [m].
  double place_release_distance = 0.05;
  /// Pick/Place fail before moving when the object (pick) or the pre-pose (place) is outside the workspace
  /// (HEAD; absent in the paper era).
  bool workspace_precheck = true;
  /// Pull/Push skip the approach-contact and moved-object checks of non-argument objects (paper era: true).
  bool pull_push_allow_collisions = false;
  /// Box-size table of the scene builders: "head" or "paper".
  std::string box_sizes = kBoxSizesHead;

  /// The paper-era preset (reference §9): 1/240 s, old box sizes, Pull/Push allow collisions, aabb ε 0.01,
  /// no Pick/Place workspace pre-check.
  static SimulationConfig paper_era();

  /// Throws stap::InvalidArgumentError naming the first field out of its domain.
  void validate() const;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Choices;
    using stap::config::Range;
    a.field("time_step", time_step, "physics step [s]", Range{1e-4, 0.05});
    a.field("solver_iterations", solver_iterations, "QuickStep iterations", Range{1, 1000});
    a.field("gravity", gravity, "gravity along z [m/s^2]", Range{-50.0, 0.0});
    a.field("friction_object", friction_object, "object friction coefficient", Range{0.0, 10.0});
    a.field("friction_table", friction_table, "table friction coefficient", Range{0.0, 10.0});
    a.field("friction_robot", friction_robot, "pad/link friction coefficient", Range{0.0, 10.0});
    a.field("world_erp", world_erp, "world ERP", Range{0.0, 1.0});
    a.field("world_cfm", world_cfm, "world CFM", Range{0.0, 1.0});
    a.field("contact_soft_erp", contact_soft_erp, "contact soft ERP", Range{0.0, 1.0});
    a.field("contact_soft_cfm", contact_soft_cfm, "contact soft CFM", Range{0.0, 1.0});
    a.field("surface_layer", surface_layer, "contact surface layer [m]", Range{0.0, 0.01});
    a.field("max_correcting_velocity", max_correcting_velocity, "ERP correcting velocity cap [m/s]",
            Range{0.0, 100.0});
    a.field("max_contacts_per_pair", max_contacts_per_pair, "contacts per geom pair", Range{1, 64});
    a.field("auto_disable_linear", auto_disable_linear, "auto-disable linear threshold [m/s]", Range{0.0, 1.0});
    a.field("auto_disable_angular", auto_disable_angular, "auto-disable angular threshold [rad/s]", Range{0.0, 1.0});
    a.field("auto_disable_samples", auto_disable_samples, "auto-disable averaging samples", Range{1, 100});
    a.field("auto_disable_steps", auto_disable_steps, "auto-disable idle steps", Range{1, 10000});
    a.field("space", space, "collision space", Choices{"simple", "quadtree", "hash"});
    a.field("skip_sleeping_pairs", skip_sleeping_pairs, "skip pairs of sleeping bodies (ode_notes P6)");
    a.field("hand_speed", hand_speed, "peak Cartesian hand speed [m/s]", Range{0.01, 5.0});
    a.field("joint_speed", joint_speed, "peak joint speed of free-space moves [rad/s]", Range{0.01, 10.0});
    a.field("drag_speed", drag_speed, "peak pull/push speed [m/s]", Range{0.01, 2.0});
    a.field("drag_stiffness", drag_stiffness, "hook stiffness while dragging, 0 = rigid [N/m]", Range{0.0, 1e6});
    a.field("drag_damping", drag_damping, "hook damping while dragging [N s/m]", Range{0.0, 1e4});
    a.field("finger_close_speed", finger_close_speed, "pad closing speed [m/s]", Range{0.001, 1.0});
    a.field("finger_open_speed", finger_open_speed, "pad opening speed [m/s]", Range{0.001, 1.0});
    a.field("collision_links", collision_links, "arm links (1..7) with collision geoms");
    a.field("pre_pose_height", pre_pose_height, "pre/post pose height [m]", Range{0.05, 1.0});
    a.field("hook_drag_height", hook_drag_height, "hook height while pulling/pushing [m]", Range{0.0, 0.3});
    a.field("min_pad_clearance", min_pad_clearance, "pad clearance above the table on picks [m]", Range{0.0, 0.1});
    a.field("ik_position_tolerance", ik_position_tolerance, "IK position tolerance [m]", Range{1e-6, 0.05});
    a.field("ik_orientation_tolerance", ik_orientation_tolerance, "IK orientation tolerance [rad]",
            Range{1e-6, 0.5});
    a.field("path_check_resolution", path_check_resolution, "free-space check spacing [m]", Range{1e-3, 0.5});
    a.field("free_space_planner", free_space_planner, "free-space moves: plan around obstacles or straight only",
            Choices{"ompl", "straight_line"});
    a.field("transit_max_checks", transit_max_checks, "collision checks per transit query", Range{1, 100000000});
    a.field("transit_time_limit", transit_time_limit, "wall time per transit query [s]", Range{0.001, 600.0});
    a.field("jam_force", jam_force, "jam contact force [N]", Range{0.0, 1e6});
    a.field("jam_depth", jam_depth, "jam penetration depth [m]", Range{0.0, 1.0});
    a.field("guard_force", guard_force, "guarded-descent stop force [N]", Range{0.0, 1e6});
    a.field("settle_linear", settle_linear, "rest linear speed [m/s]", Range{0.0, 1.0});
    a.field("settle_angular", settle_angular, "rest angular speed [rad/s]", Range{0.0, 10.0});
    a.field("settle_steps", settle_steps, "consecutive rest steps", Range{1, 1000});
    a.field("settle_timeout", settle_timeout, "settle timeout after a primitive [s]", Range{0.0, 60.0});
    a.field("reset_settle_timeout", reset_settle_timeout, "settle timeout at reset [s]", Range{0.0, 60.0});
    a.field("workspace_x_min", workspace_x_min, "workspace minimum x [m]", Range{-1.0, 1.0});
    a.field("workspace_radius", workspace_radius, "workspace radius [m]", Range{0.0, 2.0});
    a.field("aabb_epsilon", aabb_epsilon, "'above' tolerance [m]", Range{0.0, 0.5});
    a.field("min_pull_distance", min_pull_distance, "minimum pull distance [m]", Range{0.0, 1.0});
    a.field("min_push_distance", min_push_distance, "minimum push distance [m]", Range{0.0, 1.0});
    a.field("moved_distance", moved_distance, "moved-object distance [m]", Range{0.0, 1.0});
    a.field("moved_angle", moved_angle, "moved-object angle [rad]", Range{0.0, 3.2});
    a.field("upright_cos", upright_cos, "upright cosine", Range{0.0, 1.0});
    a.field("grasp_normal_cos", grasp_normal_cos, "grasp normal cosine", Range{0.0, 1.0});
    a.field("place_release_distance", place_release_distance, "max release height above target [m]",
            Range{0.0, 1.0});
    a.field("workspace_precheck", workspace_precheck, "Pick/Place workspace pre-check (HEAD)");
    a.field("pull_push_allow_collisions", pull_push_allow_collisions, "Pull/Push ALLOW_COLLISIONS (paper era)");
    a.field("box_sizes", box_sizes, "box-size table of the scene builders", Choices{"head", "paper"});
  }
};

}  // namespace stap::sim
