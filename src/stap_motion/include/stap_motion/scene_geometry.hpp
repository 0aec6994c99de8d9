#pragma once

/// @file
/// Collision primitives of the tabletop objects, in each object's own frame, and the object the hand carries.
///
/// The shapes are the ones the simulator builds its ODE geoms from (stap_sim world.cpp; reference §1.3):
///   - table: one box 1.2 × 0.9 × 0.05 about its frame (the table centre, top face at z = +0.025);
///   - box: one box of `box_size` about its geometric centre;
///   - hook (frame = bounding-box centre, default lengths, handle_y = −1): a handle capsule of overall length
///     0.38 along x centred at (−0.01, −0.09, 0), a head capsule of overall length 0.2 along y centred at
///     (0.18, 0.01, 0), and a sphere at the joint (0.18, −0.09, 0), all of radius 0.02 ("overall" counts the
///     caps: the cylinder parts are 0.34 and 0.16 long); handle_y > 0 mirrors it in y;
///   - rack (frame = centre of the top face): the top slab (x × y × 0.01) below the frame, four 0.01 × 0.01
///     legs in the corners down to 0.01 above the floor, and two bars (x × 0.01 × 0.01) along x joining the
///     legs at the floor.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stap_core/object_state.hpp"
#include "stap_motion/link_geometry.hpp"

namespace stap::motion {

/// The collision primitives of `object`, each with `link = LinkGeometry::kWorld` and `offset` = the part's
/// pose in the object frame; names are "<object>/<part>" (e.g. "hook/handle", "rack/leg_2").
/// Zero shape features (box_size of a rack, hook lengths) fall back to the reference defaults.
/// @throws stap::InvalidArgumentError for a box without a positive, finite size.
std::vector<LinkGeometry> object_geometry(const SceneObject& object);

/// An object carried rigidly by the gripper: its shape (object.state's pose is ignored) and its pose in the
/// end-effector frame (WorldSnapshot::grasp_transform).
struct AttachedObject {
  SceneObject object;
  Eigen::Isometry3d object_in_end_effector = Eigen::Isometry3d::Identity();
};

/// Radius of the smallest sphere about the part's frame origin that contains the part.
double bounding_radius(const LinkGeometry& part);

}  // namespace stap::motion
