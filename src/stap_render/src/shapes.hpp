#pragma once

/// @file
/// Internal: solid shapes in the world (boxes, cylinders, capsules, spheres) and their conversion into shaded
/// 2-D draw items for one view.

#include <vector>

#include <Eigen/Geometry>

#include "canvas.hpp"
#include "stap_render/projection.hpp"
#include "stap_render/render.hpp"

namespace stap::render::detail {

/// A solid in the world. Cylinders and capsules have their axis along the frame's local z, centred on the
/// frame origin; boxes are centred on the origin and aligned with the frame.
struct Shape {
  enum Type { kBox, kCylinder, kCapsule, kSphere };
  Type type = kBox;
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box full extents
  double radius = 0.0;                              ///< cylinder, capsule, sphere
  double length = 0.0;                              ///< cylinder length; capsule distance between cap centres
  Color color;
  int layer = 1;
  int owner = -1;             ///< scene object index, for labels (−1: none)
  double alpha_top = 1.0;     ///< opacity in the top view
  double alpha_oblique = 1.0; ///< opacity in the oblique view
  bool outline = true;
  int group = -1;             ///< see DrawItem::group
};

/// The light: a direction toward the light (unit) and the ambient share of the intensity.
struct Lighting {
  Eigen::Vector3d toward_light = Eigen::Vector3d(0.35, -0.45, 1.0).normalized();
  double ambient = 0.45;
  /// Intensity of a surface with normal n: ambient + (1 − ambient) · max(0, n · toward_light).
  double intensity(const Eigen::Vector3d& normal) const;
};

/// Appends the draw items of `shape` as seen through `projection` (nothing if it cannot be projected).
void add_shape(const Shape& shape, const ViewProjection& projection, bool top_view, const Lighting& lighting,
               std::vector<DrawItem>* items);

}  // namespace stap::render::detail
