#pragma once

// Internal: the few ODE helpers stap_motion's collision code shares. ODE is a private dependency of
// stap_motion; no public header includes this file.

#include <ode/ode.h>

#include <Eigen/Geometry>

#include "stap_motion/link_geometry.hpp"

namespace stap::motion::detail {

/// dInitODE2 once per process (the simulator may have initialised ODE as well; ODE counts the calls).
void init_ode();

/// A geom (in no space, without a body) for `part`, grown by `inflation` on every side (capsule and sphere
/// radii; box half extents).
dGeomID create_geom(const LinkGeometry& part, double inflation);

/// Places a body-less geom at `pose`.
inline void set_geom_pose(dGeomID geom, const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d& p = pose.translation();
  dGeomSetPosition(geom, p.x(), p.y(), p.z());
  const Eigen::Matrix3d& r = pose.linear();
  dMatrix3 m;
  for (int i = 0; i < 3; ++i) {
    m[4 * i + 0] = r(i, 0);
    m[4 * i + 1] = r(i, 1);
    m[4 * i + 2] = r(i, 2);
    m[4 * i + 3] = 0;
  }
  dGeomSetRotation(geom, m);
}

}  // namespace stap::motion::detail
