#include "stap_render/projection.hpp"

#include <cmath>
#include <string>

#include "stap_core/errors.hpp"

namespace stap::render {

SceneLayout scene_layout(const RenderOptions& options) {
  SceneLayout layout;
  const int width = 2 * options.view_width;
  layout.image = cv::Size(width, options.header_height + options.view_height + options.footer_height);
  layout.header = cv::Rect(0, 0, width, options.header_height);
  layout.top_view = cv::Rect(0, options.header_height, options.view_width, options.view_height);
  layout.oblique_view = cv::Rect(options.view_width, options.header_height, options.view_width, options.view_height);
  layout.footer = cv::Rect(0, options.header_height + options.view_height, width, options.footer_height);
  return layout;
}

cv::Size scene_image_size(const RenderOptions& options) { return scene_layout(options).image; }

// ---------------------------------------------------------------------------------------------------- top view

TopViewProjection::TopViewProjection(const RenderOptions& options)
    : ViewProjection(scene_layout(options).top_view),
      center_world_(options.top_view_center.x(), options.top_view_center.y()),
      scale_(options.top_view_scale) {
  const cv::Rect& view = viewport();
  // The centre of the view in continuous pixel coordinates (pixel centres at integers).
  center_pixel_ = cv::Point2d(view.x + (view.width - 1) / 2.0, view.y + (view.height - 1) / 2.0);
}

cv::Point2d TopViewProjection::world_to_pixel(const Eigen::Vector3d& world) const {
  // x up the image (−v), y to the left (−u).
  return {center_pixel_.x - (world.y() - center_world_.y()) * scale_,
          center_pixel_.y - (world.x() - center_world_.x()) * scale_};
}

Eigen::Vector2d TopViewProjection::pixel_to_world(const cv::Point2d& pixel) const {
  return {center_world_.x() - (pixel.y - center_pixel_.y) / scale_,
          center_world_.y() - (pixel.x - center_pixel_.x) / scale_};
}

std::optional<ProjectedPoint> TopViewProjection::project(const Eigen::Vector3d& world) const {
  if (!world.allFinite()) return std::nullopt;
  return ProjectedPoint{world_to_pixel(world), -world.z()};
}

Eigen::Vector3d TopViewProjection::toward_camera(const Eigen::Vector3d&) const { return Eigen::Vector3d::UnitZ(); }

double TopViewProjection::pixels_per_metre(const Eigen::Vector3d&) const { return scale_; }

// ------------------------------------------------------------------------------------------------ oblique view

ObliqueProjection::ObliqueProjection(const RenderOptions& options)
    : ViewProjection(scene_layout(options).oblique_view), eye_(options.oblique.eye) {
  const ObliqueCamera& camera = options.oblique;
  if (!camera.eye.allFinite() || !camera.target.allFinite() || !std::isfinite(camera.vertical_fov_deg)) {
    throw InvalidArgumentError("oblique camera: eye, target and field of view must be finite");
  }
  const Eigen::Vector3d direction = camera.target - camera.eye;
  if (direction.norm() < 1e-6) throw InvalidArgumentError("oblique camera: eye and target coincide");
  forward_ = direction.normalized();
  const Eigen::Vector3d right = forward_.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-3) {
    throw InvalidArgumentError("oblique camera: looking straight up or down, image up (world z) is undefined");
  }
  right_ = right.normalized();
  up_ = right_.cross(forward_);
  if (!(camera.vertical_fov_deg > 1.0 && camera.vertical_fov_deg < 170.0)) {
    throw InvalidArgumentError("oblique camera: vertical_fov_deg must be in (1, 170), got " +
                               std::to_string(camera.vertical_fov_deg));
  }
  const cv::Rect& view = viewport();
  center_pixel_ = cv::Point2d(view.x + (view.width - 1) / 2.0, view.y + (view.height - 1) / 2.0);
  focal_ = 0.5 * view.height / std::tan(0.5 * camera.vertical_fov_deg * M_PI / 180.0);
}

std::optional<ProjectedPoint> ObliqueProjection::project(const Eigen::Vector3d& world) const {
  if (!world.allFinite()) return std::nullopt;
  const Eigen::Vector3d d = world - eye_;
  const double depth = d.dot(forward_);
  if (depth < kNearPlane) return std::nullopt;
  return ProjectedPoint{{center_pixel_.x + focal_ * d.dot(right_) / depth, center_pixel_.y - focal_ * d.dot(up_) / depth},
                        depth};
}

Eigen::Vector3d ObliqueProjection::toward_camera(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d d = eye_ - world;
  const double n = d.norm();
  return n > 1e-12 ? Eigen::Vector3d(d / n) : Eigen::Vector3d(-forward_);
}

double ObliqueProjection::pixels_per_metre(const Eigen::Vector3d& world) const {
  const double depth = (world - eye_).dot(forward_);
  return focal_ / std::max(depth, kNearPlane);
}

}  // namespace stap::render
