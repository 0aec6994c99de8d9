#include "stap_perception/camera_model.hpp"

#include <cmath>
#include <string>

#include "stap_core/errors.hpp"

namespace stap::perception {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidArgumentError("camera: " + what);
}
}  // namespace

PinholeCamera::PinholeCamera(CameraInfo info) : info_(std::move(info)) {
  require(info_.width > 0 && info_.height > 0, "image size must be positive, got " + std::to_string(info_.width) +
                                                   "x" + std::to_string(info_.height));
  require(std::isfinite(info_.fx) && info_.fx > 0, "focal length fx must be positive, got " + std::to_string(info_.fx));
  require(std::isfinite(info_.fy) && info_.fy > 0, "focal length fy must be positive, got " + std::to_string(info_.fy));
  require(std::isfinite(info_.cx) && std::isfinite(info_.cy), "principal point must be finite");
  for (double d : info_.distortion) require(std::isfinite(d), "distortion coefficients must be finite");
}

bool PinholeCamera::distorted() const {
  for (double d : info_.distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

Eigen::Vector2d PinholeCamera::distort(const Eigen::Vector2d& p) const {
  const auto& d = info_.distortion;
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
          y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y};
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& c) const {
  if (!(c.z() > 1e-3) || !c.allFinite()) return std::nullopt;
  const Eigen::Vector2d q = distort(Eigen::Vector2d(c.x() / c.z(), c.y() / c.z()));
  return Eigen::Vector2d(info_.fx * q.x() + info_.cx, info_.fy * q.y() + info_.cy);
}

Eigen::Vector2d PinholeCamera::normalized(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d target((pixel.x() - info_.cx) / info_.fx, (pixel.y() - info_.cy) / info_.fy);
  if (!distorted()) return target;
  // Fixed-point iteration as OpenCV's undistortPoints, then Newton steps with a numeric Jacobian, so that
  // project(normalized(p)) == p to well under a thousandth of a pixel for moderate distortion.
  Eigen::Vector2d x = target;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d r = distort(x) - target;
    if (r.norm() < 1e-12) break;
    const double h = 1e-7;
    Eigen::Matrix2d j;
    j.col(0) = (distort(x + Eigen::Vector2d(h, 0)) - distort(x)) / h;
    j.col(1) = (distort(x + Eigen::Vector2d(0, h)) - distort(x)) / h;
    x -= j.inverse() * r;
  }
  return x;
}

Eigen::Vector3d PinholeCamera::ray(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d n = normalized(pixel);
  return Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
}

std::optional<Eigen::Vector3d> intersect_horizontal_plane(const PinholeCamera& camera,
                                                          const Eigen::Isometry3d& world_from_camera,
                                                          const Eigen::Vector2d& pixel, double height) {
  const Eigen::Vector3d origin = world_from_camera.translation();
  const Eigen::Vector3d direction = world_from_camera.linear() * camera.ray(pixel);
  if (std::abs(direction.z()) < 1e-9) return std::nullopt;
  const double s = (height - origin.z()) / direction.z();
  if (!(s > 0)) return std::nullopt;
  return origin + s * direction;
}

}  // namespace stap::perception
