#pragma once

/// @file
/// A box's pose from its colour blob: the box, of known extents, standing upright (or lying on a side) on a
/// horizontal support at a known height, is moved in x, y and yaw until its silhouette (the convex hull of its
/// eight projected corners) runs through the blob's outline; residuals are robust (Cauchy) so that an occluder
/// cutting into the blob bends the fit little.

#include <vector>

#include <Eigen/Geometry>

#include "stap_perception/camera_model.hpp"
#include "stap_perception/color_segmentation.hpp"

namespace stap::perception {

enum class BoxResting {
  kUpright,     ///< its z axis vertical (how every task places a box)
  kOnSideX,     ///< tipped about its x axis (its y extent vertical)
  kOnSideY,     ///< tipped about its y axis (its x extent vertical)
};

struct BoxFit {
  BoxResting resting = BoxResting::kUpright;
  double support_z = 0.0;
  Eigen::Isometry3d world_from_box = Eigen::Isometry3d::Identity();
  double yaw = 0.0;
  /// Mean robust cost per outline point (Cauchy, scale residual_scale).
  double cost = 0.0;
  /// RMS residual of the inlier outline points [px] and the share of inliers.
  double rms_px = 0.0;
  double inlier_fraction = 0.0;
  /// Blob pixels over the fitted silhouette's area: about the visible share of the box.
  double coverage = 0.0;
  /// The fitted silhouette (pixel polygon), for overlays.
  std::vector<Eigen::Vector2d> silhouette;
};

/// The best pose of a box of `size` resting as `resting` on the plane z = `support_z`.
BoxFit fit_box(const PinholeCamera& camera, const Eigen::Isometry3d& world_from_camera, const ColorBlob& blob,
               const Eigen::Vector3d& size, BoxResting resting, double support_z, const BoxFitConfig& config);

/// The silhouette of a box pose: convex hull of its projected corners (counter-clockwise in the image).
std::vector<Eigen::Vector2d> box_silhouette(const PinholeCamera& camera, const Eigen::Isometry3d& camera_from_box,
                                            const Eigen::Vector3d& size);

/// The yaw of an upright box reduced by its footprint's symmetry: into (−45°, 45°] for a square footprint
/// (equal x and y extents within 1 mm), else (−90°, 90°].
double symmetric_yaw(double yaw, const Eigen::Vector3d& size);

/// Of the yaws that look the same as `yaw` for an upright box of `size` (yaw + k·90° for a square footprint,
/// yaw + k·180° otherwise), the one nearest to `reference`, wrapped into (−π, π]. The camera fixes a box's yaw
/// only modulo that symmetry, but whoever executes a primitive in the box's frame has its own representative
/// (the robot's, the simulator's); a perceived yaw given in another one turns every grasp offset by a quarter
/// turn.
double equivalent_yaw_nearest(double yaw, double reference, const Eigen::Vector3d& size);

}  // namespace stap::perception
