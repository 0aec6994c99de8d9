#pragma once

/// @file
/// Object specifications and simple canonical scenes. A scene is just the ordered list of stap::SceneObject
/// that Simulator::reset takes: name, kind and ObjectState (pose + shape features) fully describe an
/// object, so a later predicate-based scene generator only has to produce such a list.
///
/// Object frames (reference §1.3): a box's frame is its geometric centre; the hook's frame is the centre of
/// its bounding box [0.40, 0.22, 0.04] with the handle along x at y = −0.09 and the head along y at x = 0.18;
/// the rack's frame is the centre of its top face (so a rack standing on the table has z = 0.16).

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stap_core/object_state.hpp"
#include "stap_sim/simulation_config.hpp"

namespace stap::sim {

/// Reference table: 1.2 × 0.9 × 0.05 m, top at z = 0, centred at x = 0.3.
inline constexpr double kTableLengthX = 1.2;
inline constexpr double kTableWidthY = 0.9;
inline constexpr double kTableThickness = 0.05;
inline constexpr double kTableCenterX = 0.3;

/// Hook geometry of every reference task (objects.py class Hook).
inline constexpr double kHookHeadLength = 0.2;
inline constexpr double kHookHandleLength = 0.38;
inline constexpr double kHookHandleY = -1.0;
inline constexpr double kHookRadius = 0.02;
inline constexpr double kHookMass = 0.1;

/// Rack geometry (class Rack): 0.22 × 0.32 × 0.16 m, top and leg thickness 0.01, 1 kg.
inline constexpr double kRackSizeX = 0.22;
inline constexpr double kRackSizeY = 0.32;
inline constexpr double kRackHeight = 0.16;
inline constexpr double kRackThickness = 0.01;
inline constexpr double kRackMass = 1.0;

inline constexpr double kBoxMass = 0.1;

/// Size of a named reference box ("blue_box", "red_box", "yellow_box", "cyan_box") from the HEAD table or
/// the paper-era table (`box_sizes` = "head" or "paper").
/// @throws stap::NotFoundError for another name; stap::InvalidArgumentError for another table.
Eigen::Vector3d default_box_size(const std::string& name, const std::string& box_sizes = kBoxSizesHead);

/// The table as a scene object (static; its pose is the table centre (0.3, 0, −0.025)).
SceneObject make_table();

/// A box of `size` resting upright on a support whose top is at `support_z`, at (x, y) with `yaw`.
SceneObject make_box(const std::string& name, const Eigen::Vector3d& size, double x, double y, double yaw,
                     double support_z = 0.0);

/// The reference hook lying flat on the table at (x, y) with `yaw` (frame = bbox centre, z = radius).
SceneObject make_hook(double x, double y, double yaw, const std::string& name = "hook");

/// The reference rack standing on the table at (x, y) with `yaw` (frame = top-face centre, z = 0.16).
SceneObject make_rack(double x, double y, double yaw, const std::string& name = "rack");

/// Half extents of an object's axis-aligned footprint in its own frame (box: size/2; hook: 0.2 × 0.11;
/// rack: 0.11 × 0.16; table: 0.6 × 0.45), with the z extents below/above the frame origin.
struct LocalExtents {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
};
LocalExtents local_extents(const SceneObject& object);

/// Canonical scenes for tests and benchmarks. Each draws small pose noise from `rng` (±`position_noise` m,
/// yaw uniform in ±`yaw_noise` rad about the canonical yaw); pass zero noise for the exact canonical scene.
struct CanonicalSceneOptions {
  double position_noise = 0.02;
  double yaw_noise = 0.3;
  std::string box_sizes = kBoxSizesHead;
};

/// Pick: table, one box in the workspace at about (0.5, 0.0); a second box well clear at (0.45, 0.25).
std::vector<SceneObject> pick_scene(std::mt19937_64& rng, const CanonicalSceneOptions& options = {});

/// Place: table, rack in the workspace at (0.44, −0.33) turned by π/2, the box to place at about (0.5, 0.1).
/// Pick the box first (it starts on the table), then place it on the rack or the table.
std::vector<SceneObject> place_scene(std::mt19937_64& rng, const CanonicalSceneOptions& options = {});

/// Pull: table, hook in the workspace at about (0.45, −0.15) with yaw 0, a box beyond the workspace at about
/// (0.76, 0.05). Pick the hook first.
std::vector<SceneObject> pull_scene(std::mt19937_64& rng, const CanonicalSceneOptions& options = {});

/// Push: table, rack beyond the workspace at (0.82, 0.0) with yaw 0, hook at about (0.46, −0.25), a box in
/// the workspace at about (0.52, 0.0) in front of the rack. Pick the hook first.
std::vector<SceneObject> push_scene(std::mt19937_64& rng, const CanonicalSceneOptions& options = {});

}  // namespace stap::sim
