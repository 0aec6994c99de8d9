#pragma once

/// @file
/// The synthetic camera: a simulator snapshot drawn as the cell camera would see it (the table and its tags,
/// the boxes in their colours, the hook and the rack with their tags, the arm as an occluder), then degraded by a
/// named noise model. Alongside the image it returns the ground truth perception is measured against: a label
/// image, every object's visible share, every tag's projected size and visibility, and the miscalibrated camera
/// file perception is handed.
///
/// Drawing: the object primitives of stap_motion's object_geometry() and the arm's collision geometry, as flat
/// shaded convex polygons in painter's order (table, table tags, then objects far to near), anti-aliased with
/// sub-pixel vertices; lens distortion is applied by remapping the ideal pinhole image. Tags are the family's
/// bitmaps (TagFamily::bitmap) on white plates with a margin of `tag_margin_cells` cells around the bitmap's own
/// white border.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stap_core/snapshot.hpp"
#include "stap_perception/camera_model.hpp"
#include "stap_perception/perception_config.hpp"

namespace stap::perception {

/// The degradations of a real camera. Defaults: the model (σ = 3 grey levels, blur σ = 1 px, ±20 %
/// exposure, JPEG quality 90, a calibration off by 1 % in focal length and 5 mm / 0.5° in the extrinsics).
struct NoiseModel {
  double pixel_sigma = 3.0;
  double blur_sigma = 1.0;
  double exposure = 0.2;          ///< gain drawn uniformly from [1 − exposure, 1 + exposure]
  int jpeg_quality = 90;          ///< 0: no JPEG round trip
  double focal_error = 0.01;      ///< the believed fx, fy are off by ± this fraction
  double position_error = 0.005;  ///< believed camera position off by this distance [m], random direction
  double angle_error_deg = 0.5;   ///< believed camera orientation off by this angle, random axis

  /// No noise and an exact calibration.
  static NoiseModel none();
};

/// Colours (RGB) and light of the drawing.
struct Appearance {
  std::map<std::string, cv::Vec3b> box_rgb{{"blue_box", {40, 95, 225}},
                                           {"red_box", {215, 45, 40}},
                                           {"yellow_box", {240, 205, 30}},
                                           {"cyan_box", {20, 195, 215}}};
  cv::Vec3b other_box_rgb{150, 150, 150};
  cv::Vec3b table_rgb{205, 203, 198};
  cv::Vec3b floor_rgb{80, 80, 84};
  cv::Vec3b hook_rgb{95, 85, 110};
  cv::Vec3b rack_rgb{160, 112, 70};
  cv::Vec3b arm_rgb{222, 224, 228};
  cv::Vec3b gripper_rgb{70, 72, 78};
  Eigen::Vector3d light{0.3, -0.25, 1.0};  ///< toward the light (normalised when used)
  double ambient = 0.5;
  int tag_margin_cells = 2;  ///< white cells around the bitmap (which has its own one-cell white border)
};

struct ObjectTruth {
  std::string name;
  int label = 0;               ///< its value in SyntheticView::labels
  int visible_pixels = 0;
  int full_pixels = 0;         ///< drawn alone (nothing in front)
  double visible_fraction() const { return full_pixels > 0 ? static_cast<double>(visible_pixels) / full_pixels : 0.0; }
};

struct TagTruth {
  int id = -1;
  std::string object;
  double min_edge_px = 0.0;    ///< shortest projected edge of the black square
  double visible_fraction = 0.0;  ///< of its whole plate (the tag and its white margin)
  bool inside_image = false;
};

struct SyntheticView {
  cv::Mat image;               ///< what the camera delivers (8-bit BGR, noise applied)
  cv::Mat labels;              ///< CV_8UC1: 0 floor, 1 table, 2.. objects in snapshot order, 200 arm, 201.. tag plates
  std::vector<ObjectTruth> objects;
  std::vector<TagTruth> tags;
  CameraInfo believed_camera;  ///< the camera file perception gets (miscalibrated by the noise model)
  double exposure_gain = 1.0;
};

class SyntheticCamera {
 public:
  /// `camera`: the true camera (its parent_from_camera is the true mounting pose in the world); `layout`: the tags
  /// and mounts (PerceptionConfig's apriltag and mounts).
  /// @throws stap::InvalidArgumentError / stap::ConfigError for a bad camera or layout.
  SyntheticCamera(CameraInfo camera, PerceptionConfig layout, Appearance appearance = {});
  ~SyntheticCamera();
  SyntheticCamera(SyntheticCamera&&) noexcept;
  SyntheticCamera& operator=(SyntheticCamera&&) noexcept;

  /// The snapshot seen through the camera; `seed` draws the noise and the miscalibration.
  SyntheticView render(const WorldSnapshot& snapshot, const NoiseModel& noise, std::uint64_t seed) const;

  /// The clean drawing (no noise) and its labels, filling `view` except believed_camera and exposure_gain.
  void draw(const WorldSnapshot& snapshot, SyntheticView& view) const;

  const CameraInfo& camera() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The noise model applied to a clean BGR image (exposure, blur, pixel noise, JPEG); returns the gain used.
double apply_image_noise(cv::Mat& bgr, const NoiseModel& noise, std::uint64_t seed);
/// `camera` with its focal lengths and mounting pose perturbed as the noise model says.
CameraInfo miscalibrate(const CameraInfo& camera, const NoiseModel& noise, std::uint64_t seed);

}  // namespace stap::perception
