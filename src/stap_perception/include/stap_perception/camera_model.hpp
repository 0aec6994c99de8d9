#pragma once

/// @file
/// A pinhole camera with plumb-bob (OpenCV / ROS) distortion, read from the camera-info YAML a ROS user already
/// has (`image_width`, `image_height`, `camera_name`, `camera_matrix`, `distortion_model`,
/// `distortion_coefficients`, `rectification_matrix`, `projection_matrix`) plus the frame names and a nominal
/// mounting pose (`frame_id`, `parent_frame`, `parent_from_camera`), which perception only uses as a first guess:
/// the table tags re-estimate the extrinsics on every image.
///
/// Frames: the camera frame is the optical frame (x right, y down, z forward), as in ROS and OpenCV.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stap::perception {

/// Intrinsics and frame names of one camera (the contents of its YAML file).
struct CameraInfo {
  std::string camera_name = "camera";
  std::string frame_id = "camera_optical_frame";
  std::string parent_frame = "world";
  int width = 640;
  int height = 480;
  double fx = 600.0;
  double fy = 600.0;
  double cx = 319.5;
  double cy = 239.5;
  /// k1, k2, p1, p2, k3 (plumb_bob); zeros for an ideal lens.
  std::array<double, 5> distortion{0, 0, 0, 0, 0};
  /// Rectification and projection matrices (monocular: R = I, P = [K | 0]); kept for round trips.
  Eigen::Matrix3d rectification = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 4> projection = Eigen::Matrix<double, 3, 4>::Zero();
  /// Nominal pose of the camera's optical frame in parent_frame (parent ← camera).
  Eigen::Isometry3d parent_from_camera = Eigen::Isometry3d::Identity();
};

/// Reads a camera YAML file. @throws stap::ConfigError naming the key and the cause: unreadable file, bad YAML,
/// a missing or malformed matrix, a non-positive size or focal length, an unknown distortion model.
CameraInfo load_camera_info(const std::string& path);
/// The same from YAML text (`source` names it in messages).
CameraInfo parse_camera_info(const std::string& yaml_text, const std::string& source = "camera YAML");
/// The YAML text of `info` (parse_camera_info reads it back exactly).
std::string camera_info_to_yaml(const CameraInfo& info);

/// Projection and back-projection with one camera's intrinsics.
class PinholeCamera {
 public:
  /// @throws stap::InvalidArgumentError if the size or a focal length is not positive or a value not finite.
  explicit PinholeCamera(CameraInfo info);

  const CameraInfo& info() const { return info_; }
  int width() const { return info_.width; }
  int height() const { return info_.height; }

  /// Pixel of a point in the camera frame (distortion applied, as cv::projectPoints); std::nullopt when the
  /// point is not in front of the camera (z ≤ 1 mm).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& in_camera) const;
  /// The undistorted normalised image point (x/z, y/z) seen at `pixel` (iterative inversion of the distortion).
  Eigen::Vector2d normalized(const Eigen::Vector2d& pixel) const;
  /// Unit ray in the camera frame through `pixel`.
  Eigen::Vector3d ray(const Eigen::Vector2d& pixel) const;
  /// True when the camera has a non-zero distortion coefficient.
  bool distorted() const;

 private:
  Eigen::Vector2d distort(const Eigen::Vector2d& normalized) const;
  CameraInfo info_;
};

/// Where the ray of `pixel` from a camera at `world_from_camera` meets the horizontal plane z = `height`;
/// std::nullopt when the ray runs parallel to it or away from it.
std::optional<Eigen::Vector3d> intersect_horizontal_plane(const PinholeCamera& camera,
                                                          const Eigen::Isometry3d& world_from_camera,
                                                          const Eigen::Vector2d& pixel, double height);

}  // namespace stap::perception
