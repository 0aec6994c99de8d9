#include "stap_perception/box_fit.hpp"

#include <algorithm>
#include <cmath>

#include "levenberg_marquardt.hpp"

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

// Robust (Cauchy) weights over x, y and yaw.
Eigen::Vector3d minimise(const Problem& problem, const Eigen::Vector3d& start, double& cost_out) {
  const auto residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) { problem.residuals(p, r); };
  const auto cost = [&](const Eigen::VectorXd& r) { return problem.cost(r); };
  const auto weight = [&](double r) { return 1.0 / (1.0 + (r / problem.scale) * (r / problem.scale)); };
  const auto converged = [](double before, double after, const Eigen::VectorXd& step) {
    return before - after < 1e-7 && step.head<2>().norm() < 1e-6;
  };
  Eigen::VectorXd r;
  return detail::levenberg_marquardt(residuals, cost, weight, converged, start, Eigen::Vector3d(1e-4, 1e-4, 1e-3),
                                     {}, cost_out, r);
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

double equivalent_yaw_nearest(double yaw, double reference, const Eigen::Vector3d& size) {
  return std::remainder(reference + symmetric_yaw(yaw - reference, size), 2 * M_PI);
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
