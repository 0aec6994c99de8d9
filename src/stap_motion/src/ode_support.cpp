#include "ode_support.hpp"

#include <mutex>

namespace stap::motion::detail {

void init_ode() {
  static std::once_flag flag;
  std::call_once(flag, [] { dInitODE2(0); });
}

dGeomID create_geom(const LinkGeometry& part, double inflation) {
  switch (part.shape) {
    case LinkGeometry::kBox: {
      const Eigen::Vector3d size = part.box_size.array() + 2.0 * inflation;
      return dCreateBox(nullptr, size.x(), size.y(), size.z());
    }
    case LinkGeometry::kCapsule: return dCreateCapsule(nullptr, part.radius + inflation, part.length);
    case LinkGeometry::kSphere: return dCreateSphere(nullptr, part.radius + inflation);
  }
  return nullptr;
}

}  // namespace stap::motion::detail
