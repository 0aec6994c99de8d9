#pragma once

/// @file
/// The two views of render_scene() as projections from world metres to pixels of the whole image, so that a
/// test (or a tool that annotates an image) can find where a world point lands.
///
/// Pixel coordinates follow OpenCV: u to the right, v down, the centre of pixel (column i, row j) at (i, j).
/// A projected point therefore lies in pixel (round(u), round(v)), i.e. image.at<cv::Vec3b>(round(v), round(u)).

#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stap_render/render.hpp"

namespace stap::render {

/// The bands of a scene image, in image pixels.
struct SceneLayout {
  cv::Size image;
  cv::Rect header;
  cv::Rect top_view;
  cv::Rect oblique_view;
  cv::Rect footer;
};

/// The layout render_scene() uses for `options` (no validation).
SceneLayout scene_layout(const RenderOptions& options);

/// A projected point: image pixel and depth along the viewing direction (metres; larger is farther).
struct ProjectedPoint {
  cv::Point2d pixel;
  double depth = 0.0;
};

/// A projection of world points into one view of the image.
class ViewProjection {
 public:
  virtual ~ViewProjection() = default;

  /// The point's pixel and depth; std::nullopt when it is not in front of the camera (perspective only) or not
  /// finite. The pixel may lie outside viewport().
  virtual std::optional<ProjectedPoint> project(const Eigen::Vector3d& world) const = 0;

  /// Unit vector from `world` toward the camera (for back-face culling and shading).
  virtual Eigen::Vector3d toward_camera(const Eigen::Vector3d& world) const = 0;

  /// Pixels per metre of a short length at `world` perpendicular to the viewing ray.
  virtual double pixels_per_metre(const Eigen::Vector3d& world) const = 0;

  /// The view's rectangle in the image.
  const cv::Rect& viewport() const { return viewport_; }

 protected:
  explicit ViewProjection(const cv::Rect& viewport) : viewport_(viewport) {}

 private:
  cv::Rect viewport_;
};

/// The top view: orthographic from above. World +x points up the image and +y to the left (a right-handed frame
/// seen from above, z out of the image); `options.top_view_center` (x, y) lands on the view's centre;
/// `options.top_view_scale` pixels per metre. Depth is −z (higher points are nearer).
class TopViewProjection : public ViewProjection {
 public:
  explicit TopViewProjection(const RenderOptions& options);

  std::optional<ProjectedPoint> project(const Eigen::Vector3d& world) const override;
  Eigen::Vector3d toward_camera(const Eigen::Vector3d& world) const override;
  double pixels_per_metre(const Eigen::Vector3d& world) const override;

  /// Image pixel of the world point (x, y, any z). Exact inverse of pixel_to_world.
  cv::Point2d world_to_pixel(const Eigen::Vector3d& world) const;
  /// World (x, y) seen at an image pixel (the z = 0 plane).
  Eigen::Vector2d pixel_to_world(const cv::Point2d& pixel) const;

 private:
  cv::Point2d center_pixel_;
  Eigen::Vector2d center_world_;
  double scale_;
};

/// The oblique view: a pinhole camera at `options.oblique.eye` looking at `options.oblique.target`, image up
/// along world +z, focal length from the vertical field of view over the view's height.
class ObliqueProjection : public ViewProjection {
 public:
  /// @throws InvalidArgumentError if the camera is degenerate (see render_scene).
  explicit ObliqueProjection(const RenderOptions& options);

  std::optional<ProjectedPoint> project(const Eigen::Vector3d& world) const override;
  Eigen::Vector3d toward_camera(const Eigen::Vector3d& world) const override;
  double pixels_per_metre(const Eigen::Vector3d& world) const override;

  /// Camera axes in the world frame: right, up (image up) and forward (viewing direction), all unit length.
  const Eigen::Vector3d& right() const { return right_; }
  const Eigen::Vector3d& up() const { return up_; }
  const Eigen::Vector3d& forward() const { return forward_; }
  /// Focal length, pixels.
  double focal_length() const { return focal_; }

  /// Points closer than this along the viewing direction (metres) are not projected.
  static constexpr double kNearPlane = 0.05;

 private:
  Eigen::Vector3d eye_;
  Eigen::Vector3d right_;
  Eigen::Vector3d up_;
  Eigen::Vector3d forward_;
  cv::Point2d center_pixel_;
  double focal_;
};

}  // namespace stap::render
