#include "stap_perception/box_fit.hpp"

#include <algorithm>
#include <cmath>

namespace stap::perception {

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain; the image's y runs down, so "counter-clockwise" here is clockwise on screen.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

// Signed distance from q to a convex polygon (counter-clockwise in the sense above): negative inside.
double signed_distance(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  double best = 1e300;
  bool inside = true;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - q).squaredNorm());
    if (cross(a, b, q) < 0) inside = false;
  }
  return inside ? -std::sqrt(best) : std::sqrt(best);
}

double polygon_area(const std::vector<Eigen::Vector2d>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a += p[i].x() * p[(i + 1) % p.size()].y() - p[(i + 1) % p.size()].x() * p[i].y();
  return 0.5 * std::abs(a);
}

// The box's orientation for a resting mode and yaw, and the height of its centre above the support.
Eigen::Matrix3d resting_rotation(BoxResting resting, double yaw) {
  const Eigen::Matrix3d z = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  switch (resting) {
    case BoxResting::kOnSideX: return z * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    case BoxResting::kOnSideY: return z * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    case BoxResting::kUpright: break;
  }
  return z;
}

double centre_height(BoxResting resting, const Eigen::Vector3d& size) {
  switch (resting) {
    case BoxResting::kOnSideX: return 0.5 * size.y();
    case BoxResting::kOnSideY: return 0.5 * size.x();
    case BoxResting::kUpright: break;
  }
  return 0.5 * size.z();
}

struct Problem {
  const PinholeCamera& camera;
  Eigen::Isometry3d camera_from_world;
  const ColorBlob& blob;
  Eigen::Vector3d size;
  BoxResting resting;
  double centre_z;
  double scale;

  Eigen::Isometry3d pose(const Eigen::Vector3d& p) const {
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = resting_rotation(resting, p.z());
    out.translation() = Eigen::Vector3d(p.x(), p.y(), centre_z);
    return out;
  }
  // Outline pixels are pixel centres just inside the edge: the silhouette edge lies half a pixel beyond them.
  void residuals(const Eigen::Vector3d& p, Eigen::VectorXd& r) const {
    const std::vector<Eigen::Vector2d> hull = box_silhouette(camera, camera_from_world * pose(p), size);
    r.resize(blob.outline.size());
    for (std::size_t i = 0; i < blob.outline.size(); ++i) {
      r[i] = hull.size() < 3 ? 1e3 : signed_distance(hull, blob.outline[i]) + 0.5;
    }
  }
  double cost(const Eigen::VectorXd& r) const {
    double c = 0.0;
    for (int i = 0; i < r.size(); ++i) c += std::log1p((r[i] / scale) * (r[i] / scale));
    return c / std::max<Eigen::Index>(1, r.size());
  }
};

// Iteratively reweighted Gauss-Newton with Levenberg damping and a numeric Jacobian (three parameters).
Eigen::Vector3d minimise(const Problem& problem, Eigen::Vector3d p, double& cost_out) {
  Eigen::VectorXd r, r2;
  problem.residuals(p, r);
  double cost = problem.cost(r);
  double lambda = 1e-3;
  const double steps[3] = {1e-4, 1e-4, 1e-3};
  for (int iteration = 0; iteration < 25; ++iteration) {
    Eigen::MatrixXd j(r.size(), 3);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d q = p;
      q[k] += steps[k];
      problem.residuals(q, r2);
      j.col(k) = (r2 - r) / steps[k];
    }
    Eigen::VectorXd w(r.size());
    for (int i = 0; i < r.size(); ++i) w[i] = 1.0 / (1.0 + (r[i] / problem.scale) * (r[i] / problem.scale));
    const Eigen::Matrix3d h = j.transpose() * w.asDiagonal() * j;
    const Eigen::Vector3d g = j.transpose() * (w.array() * r.array()).matrix();
    bool improved = false;
    for (int attempt = 0; attempt < 6 && !improved; ++attempt) {
      Eigen::Matrix3d damped = h;
      damped.diagonal() += lambda * (h.diagonal().array() + 1e-9).matrix();
      const Eigen::Vector3d delta = -damped.ldlt().solve(g);
      const Eigen::Vector3d q = p + delta;
      problem.residuals(q, r2);
      const double c2 = problem.cost(r2);
      if (c2 < cost) {
        improved = true;
        const bool converged = cost - c2 < 1e-7 && delta.head<2>().norm() < 1e-6;
        p = q;
        r = r2;
        cost = c2;
        lambda = std::max(1e-6, lambda * 0.3);
        if (converged) iteration = 1000;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  cost_out = cost;
  return p;
}

}  // namespace

std::vector<Eigen::Vector2d> box_silhouette(const PinholeCamera& camera, const Eigen::Isometry3d& camera_from_box,
                                            const Eigen::Vector3d& size) {
  std::vector<Eigen::Vector2d> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c(((i & 1) ? 0.5 : -0.5) * size.x(), ((i & 2) ? 0.5 : -0.5) * size.y(),
                            ((i & 4) ? 0.5 : -0.5) * size.z());
    if (const auto p = camera.project(camera_from_box * c)) corners.push_back(*p);
  }
  if (corners.size() < 8) return {};
  return convex_hull(std::move(corners));
}

double symmetric_yaw(double yaw, const Eigen::Vector3d& size) {
  const double period = std::abs(size.x() - size.y()) < 1e-3 ? M_PI / 2 : M_PI;
  double y = std::fmod(yaw, period);
  if (y > period / 2) y -= period;
  if (y <= -period / 2) y += period;
  return y;
}

BoxFit fit_box(const PinholeCamera& camera, const Eigen::Isometry3d& world_from_camera, const ColorBlob& blob,
               const Eigen::Vector3d& size, BoxResting resting, double support_z, const BoxFitConfig& config) {
  const Problem problem{camera,  world_from_camera.inverse(), blob, size, resting,
                        support_z + centre_height(resting, size), config.residual_scale};
  BoxFit best;
  best.cost = 1e300;
  const auto start = intersect_horizontal_plane(camera, world_from_camera, blob.centroid, problem.centre_z);
  if (!start || blob.outline.size() < 8) return best;
  // A square footprint repeats every 90°; starting 30° apart finds the basin of the true yaw.
  const bool square = resting == BoxResting::kUpright && std::abs(size.x() - size.y()) < 1e-3;
  const int starts = square ? 3 : 6;
  Eigen::Vector3d best_p;
  for (int s = 0; s < starts; ++s) {
    double cost = 0.0;
    const Eigen::Vector3d p = minimise(problem, Eigen::Vector3d(start->x(), start->y(), s * M_PI / 6), cost);
    if (cost < best.cost) {
      best.cost = cost;
      best_p = p;
    }
  }
  best.resting = resting;
  best.support_z = support_z;
  best.world_from_box = problem.pose(best_p);
  best.yaw = std::remainder(best_p.z(), 2 * M_PI);
  Eigen::VectorXd r;
  problem.residuals(best_p, r);
  double sum = 0.0;
  int inliers = 0;
  for (int i = 0; i < r.size(); ++i) {
    if (std::abs(r[i]) <= 3.0 * config.residual_scale) {
      sum += r[i] * r[i];
      ++inliers;
    }
  }
  best.rms_px = inliers ? std::sqrt(sum / inliers) : 1e3;
  best.inlier_fraction = r.size() ? static_cast<double>(inliers) / r.size() : 0.0;
  best.silhouette = box_silhouette(camera, problem.camera_from_world * best.world_from_box, size);
  const double area = polygon_area(best.silhouette);
  best.coverage = area > 0 ? blob.pixels / area : 0.0;
  return best;
}

}  // namespace stap::perception
