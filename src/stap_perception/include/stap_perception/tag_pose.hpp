#pragma once

/// @file
/// Poses from tags: the camera in the world from the table tags (the extrinsics are estimated on every image,
/// never assumed), and the tagged objects from their tags.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stap_perception/camera_model.hpp"
#include "stap_perception/tag_detector.hpp"
#include "stap_perception/tag_layout.hpp"

namespace stap::perception {

/// Pose of a tag in the camera frame from its corners and edge length (the library's tag frame: x right, y down,
/// z into the tag), distortion included (OpenCV's IPPE for squares).
Eigen::Isometry3d camera_from_tag(const PinholeCamera& camera, const TagDetection& tag, double size);

/// The object frame seen from a tag frame, for a face-up tag mounted as `known` (object ← tag).
Eigen::Isometry3d object_from_tag(const KnownTag& known);

struct CameraPoseEstimate {
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  /// RMS reprojection error of the table tags' corners [px].
  double rms_px = 0.0;
  std::vector<int> tag_ids;
};

/// The camera pose from every detected table tag (all corners at once, refined by Levenberg–Marquardt);
/// std::nullopt when no table tag is in `detections`.
std::optional<CameraPoseEstimate> estimate_camera_pose(const PinholeCamera& camera,
                                                       const std::vector<TagDetection>& detections,
                                                       const std::vector<KnownTag>& known);

/// A tagged object's pose from its tags.
struct TaggedObjectPose {
  std::string object;
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  std::vector<int> tag_ids;
  /// Resting on the table (planar fit: x, y, yaw; z = resting_z) or free (6-DoF from the largest tag).
  bool resting = true;
  /// RMS distance between the tag corners seen and those of the fitted pose, reprojected [px].
  double rms_px = 0.0;
  double min_edge_px = 0.0;
  double decision_margin = 0.0;
};

/// Poses of the objects of config.objects whose tags are in `detections`; objects with no tag seen are absent.
std::vector<TaggedObjectPose> estimate_object_poses(const PinholeCamera& camera,
                                                    const Eigen::Isometry3d& world_from_camera,
                                                    const std::vector<TagDetection>& detections,
                                                    const std::vector<KnownTag>& known, const PerceptionConfig& config);

/// The camera pose refined jointly with the objects of `objects` that rest on the table (planar fits within
/// planar_max_residual): one least-squares fit of the table tags' corners and those objects' tag corners, over the
/// camera's six degrees of freedom and each object's x, y and yaw at its resting height. Updates those objects'
/// poses and residuals; returns `world_from_camera` unchanged when none rests.
Eigen::Isometry3d refine_camera_with_resting_objects(const PinholeCamera& camera,
                                                     const Eigen::Isometry3d& world_from_camera,
                                                     const std::vector<TagDetection>& detections,
                                                     const std::vector<KnownTag>& known,
                                                     std::vector<TaggedObjectPose>& objects,
                                                     const PerceptionConfig& config);

}  // namespace stap::perception
