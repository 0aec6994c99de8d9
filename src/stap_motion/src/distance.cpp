#include "stap_motion/distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ode_support.hpp"

namespace stap::motion {
namespace {

// The convex core of a primitive (box, segment along local z, point) in the world, and its radius.
struct Core {
  LinkGeometry::Shape shape = LinkGeometry::kSphere;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box half extents; (0, 0, L/2) for a segment
  double radius = 0.0;

  Core(const LinkGeometry& part, const Eigen::Isometry3d& pose) : shape(part.shape) {
    rotation = pose.linear();
    center = pose.translation();
    switch (shape) {
      case LinkGeometry::kBox: half = 0.5 * part.box_size; break;
      case LinkGeometry::kCapsule:
        half = Eigen::Vector3d(0, 0, 0.5 * part.length);
        radius = part.radius;
        break;
      case LinkGeometry::kSphere: radius = part.radius; break;
    }
  }

  // The point of the core farthest along `direction` (world frame).
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const {
    const Eigen::Vector3d local = rotation.transpose() * direction;
    const Eigen::Vector3d s(local.x() >= 0 ? half.x() : -half.x(), local.y() >= 0 ? half.y() : -half.y(),
                            local.z() >= 0 ? half.z() : -half.z());
    return rotation * s + center;
  }

  double scale() const { return half.norm() + radius + 1e-3; }
};

// A vertex of the Minkowski difference A − B with the support points it came from.
struct Vertex {
  Eigen::Vector3d w, a, b;
};

// The point of the convex hull of simplex[0..n) nearest the origin. Reduces the simplex to the smallest face
// containing that point (its vertices get barycentric weights `lambda`). Brute force over the ≤ 15 faces: for
// each face, project the origin onto its affine hull; among projections with non-negative weights (those that
// lie in the face) the shortest is the answer, because the true nearest point lies in the relative interior
// of some face and every other candidate lies in the hull.
Eigen::Vector3d nearest_in_hull(Vertex* simplex, int* n, double* lambda) {
  double best_norm = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  int best_mask = 0;
  double best_lambda[4] = {0, 0, 0, 0};
  const int count = *n;
  for (int size = 1; size <= count; ++size) {
    for (int mask = 1; mask < (1 << count); ++mask) {
      int members[4];
      int k = 0;
      for (int i = 0; i < count; ++i) {
        if (mask & (1 << i)) members[k++] = i;
      }
      if (k != size) continue;
      double l[4] = {1, 0, 0, 0};
      const Eigen::Vector3d& y0 = simplex[members[0]].w;
      if (k > 1) {
        // Minimise |y0 + Σ μ_i (y_i − y0)|: normal equations M μ = −Eᵀ y0.
        Eigen::Matrix<double, 3, 3> e = Eigen::Matrix3d::Zero();
        for (int i = 1; i < k; ++i) e.col(i - 1) = simplex[members[i]].w - y0;
        const int m = k - 1;
        const Eigen::Matrix3d gram = e.transpose() * e;
        const Eigen::Vector3d rhs = -(e.transpose() * y0);
        Eigen::Vector3d mu = Eigen::Vector3d::Zero();
        const double trace = gram.trace();
        if (m == 1) {
          if (gram(0, 0) <= 1e-24) continue;
          mu(0) = rhs(0) / gram(0, 0);
        } else if (m == 2) {
          const double det = gram(0, 0) * gram(1, 1) - gram(0, 1) * gram(1, 0);
          if (det <= 1e-12 * trace * trace) continue;
          mu(0) = (rhs(0) * gram(1, 1) - gram(0, 1) * rhs(1)) / det;
          mu(1) = (gram(0, 0) * rhs(1) - gram(1, 0) * rhs(0)) / det;
        } else {
          const double det = gram.determinant();
          if (det <= 1e-12 * trace * trace * trace) continue;
          mu = gram.inverse() * rhs;
        }
        double sum = 0;
        for (int i = 0; i < m; ++i) {
          l[i + 1] = mu(i);
          sum += mu(i);
        }
        l[0] = 1.0 - sum;
      }
      bool inside = true;
      for (int i = 0; i < k; ++i) inside = inside && l[i] >= -1e-12;
      if (!inside) continue;
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int i = 0; i < k; ++i) p += l[i] * simplex[members[i]].w;
      const double norm = p.squaredNorm();
      if (norm < best_norm) {
        best_norm = norm;
        best = p;
        best_mask = mask;
        for (int i = 0; i < 4; ++i) best_lambda[i] = i < k ? l[i] : 0.0;
      }
    }
  }
  // Keep only the vertices of the winning face, in order.
  Vertex kept[4];
  int k = 0;
  for (int i = 0; i < count; ++i) {
    if (best_mask & (1 << i)) {
      lambda[k] = std::max(0.0, best_lambda[k]);
      kept[k++] = simplex[i];
    }
  }
  for (int i = 0; i < k; ++i) simplex[i] = kept[i];
  *n = k;
  return best;
}

// GJK distance between the cores. Returns false when they intersect; otherwise their distance and the
// nearest points.
bool core_distance(const Core& a, const Core& b, double* distance, Eigen::Vector3d* point_a,
                   Eigen::Vector3d* point_b) {
  Vertex simplex[4];
  double lambda[4] = {1, 0, 0, 0};
  Eigen::Vector3d d = a.center - b.center;
  if (d.squaredNorm() < 1e-24) return false;  // the centres coincide: the cores overlap
  simplex[0].a = a.support(-d);
  simplex[0].b = b.support(d);
  simplex[0].w = simplex[0].a - simplex[0].b;
  int n = 1;
  Eigen::Vector3d v = simplex[0].w;
  const double tiny = 1e-10 * std::max(a.scale(), b.scale());
  for (int iteration = 0; iteration < 64; ++iteration) {
    const double vv = v.squaredNorm();
    if (vv <= tiny * tiny) return false;
    Vertex p;
    p.a = a.support(-v);
    p.b = b.support(v);
    p.w = p.a - p.b;
    // v·w is a lower bound on |v|·(true distance): stop when it no longer improves on |v|².
    if (vv - v.dot(p.w) <= 1e-12 * vv) break;
    bool repeated = false;
    for (int i = 0; i < n; ++i) repeated = repeated || (simplex[i].w - p.w).squaredNorm() <= 1e-24;
    if (repeated) break;
    simplex[n++] = p;
    v = nearest_in_hull(simplex, &n, lambda);
    if (n == 4) return false;  // the origin is inside a tetrahedron of A − B
  }
  if (v.squaredNorm() <= tiny * tiny) return false;
  Eigen::Vector3d pa = Eigen::Vector3d::Zero();
  Eigen::Vector3d pb = Eigen::Vector3d::Zero();
  double total = 0;
  for (int i = 0; i < n; ++i) total += lambda[i];
  if (total <= 0) total = 1;
  for (int i = 0; i < n; ++i) {
    pa += (lambda[i] / total) * simplex[i].a;
    pb += (lambda[i] / total) * simplex[i].b;
  }
  *distance = v.norm();
  *point_a = pa;
  *point_b = pb;
  return true;
}

// Penetration depth of two overlapping primitives from ODE's colliders (deepest of up to 8 contacts).
DistanceResult ode_penetration(const LinkGeometry& a, const Eigen::Isometry3d& pose_a, const LinkGeometry& b,
                               const Eigen::Isometry3d& pose_b) {
  detail::init_ode();
  dGeomID ga = detail::create_geom(a, 0.0);
  dGeomID gb = detail::create_geom(b, 0.0);
  detail::set_geom_pose(ga, pose_a);
  detail::set_geom_pose(gb, pose_b);
  dContactGeom contacts[8];
  const int n = dCollide(ga, gb, 8, contacts, sizeof(dContactGeom));
  DistanceResult result;
  result.point_a = pose_a.translation();
  result.point_b = pose_b.translation();
  double depth = 0.0;
  for (int i = 0; i < n; ++i) {
    if (contacts[i].depth > depth) {
      depth = contacts[i].depth;
      result.point_a = result.point_b = Eigen::Vector3d(contacts[i].pos[0], contacts[i].pos[1], contacts[i].pos[2]);
    }
  }
  result.distance = -depth;
  dGeomDestroy(ga);
  dGeomDestroy(gb);
  return result;
}

}  // namespace

DistanceResult signed_distance(const LinkGeometry& a, const Eigen::Isometry3d& frame_a, const LinkGeometry& b,
                               const Eigen::Isometry3d& frame_b) {
  const Eigen::Isometry3d pose_a = frame_a * a.offset;
  const Eigen::Isometry3d pose_b = frame_b * b.offset;
  const Core core_a(a, pose_a);
  const Core core_b(b, pose_b);
  double distance = 0.0;
  Eigen::Vector3d pa, pb;
  if (!core_distance(core_a, core_b, &distance, &pa, &pb)) return ode_penetration(a, pose_a, b, pose_b);
  DistanceResult result;
  result.distance = distance - core_a.radius - core_b.radius;
  // Move the core points out to the surfaces along the line joining them.
  const Eigen::Vector3d direction = (pb - pa) / distance;
  result.point_a = pa + core_a.radius * direction;
  result.point_b = pb - core_b.radius * direction;
  return result;
}

}  // namespace stap::motion
