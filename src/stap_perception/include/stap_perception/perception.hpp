#pragma once

/// @file
/// The perception pipeline: one camera image in, a world state out.
///
///   1. AprilTags; the table tags give the camera's pose in the world (no table tag: status kNoTableTag, no
///      objects: nothing can be placed without the table frame).
///   2. The hook and the rack from their tags (tag_pose.hpp).
///   3. The boxes from their colours (color_segmentation.hpp), each fitted upright on the table or on the rack's
///      top, and lying on a side; a box that fits lying clearly better is rejected as tipped.
/// Every object carries a confidence in [0, 1] and its pixel evidence; an object not seen is absent, never
/// guessed, and a rejected one is listed with the reason.

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stap_core/object_state.hpp"
#include "stap_perception/box_fit.hpp"
#include "stap_perception/camera_model.hpp"
#include "stap_perception/perception_config.hpp"
#include "stap_perception/tag_detector.hpp"
#include "stap_perception/tag_layout.hpp"

namespace stap::perception {

enum class PerceptionStatus {
  kOk,
  kNoTableTag,     ///< no table tag in view: the camera cannot be located
  kBadTableFit,    ///< table tags seen but their corners disagree (reprojection above max_table_reprojection)
};
const char* to_string(PerceptionStatus status);

/// What in the image supports an object.
struct PixelEvidence {
  cv::Rect bbox;
  int pixels = 0;                             ///< colour pixels (boxes) or tag area (tagged objects)
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  std::vector<int> tag_ids;                   ///< tags used
  std::vector<Eigen::Vector2d> outline;       ///< fitted silhouette or tag corners
  double residual_px = 0.0;                   ///< RMS fit residual
};

struct PerceivedObject {
  SceneObject object;
  double confidence = 0.0;
  PixelEvidence evidence;
  /// "table" or the object it stands on ("rack"); empty when not resting (a tag seen tilted or lifted).
  std::string support;
};

struct RejectedObject {
  std::string name;
  std::string reason;
  PixelEvidence evidence;
};

struct PerceptionResult {
  PerceptionStatus status = PerceptionStatus::kOk;
  /// Empty when kOk; otherwise why nothing was placed.
  std::string message;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  double table_rms_px = 0.0;
  std::vector<int> table_tags;
  std::vector<TagDetection> tags;
  /// The table first, then the tagged objects, then the boxes, in config order.
  std::vector<PerceivedObject> objects;
  std::vector<RejectedObject> rejected;
  double seconds = 0.0;

  const PerceivedObject* find(const std::string& name) const;
  /// The objects as scene objects (what a WorldState carries).
  std::vector<SceneObject> scene_objects() const;
};

class Perception {
 public:
  /// @throws stap::InvalidArgumentError for a bad camera; stap::ConfigError for a bad config.
  Perception(CameraInfo camera, PerceptionConfig config);

  /// @throws stap::InvalidArgumentError if the image is empty, not 8-bit BGR, or not the camera's size.
  PerceptionResult perceive(const cv::Mat& bgr) const;

  const PinholeCamera& camera() const { return camera_; }
  const PerceptionConfig& config() const { return config_; }

 private:
  void add_boxes(const cv::Mat& bgr, PerceptionResult& result) const;

  PinholeCamera camera_;
  PerceptionConfig config_;
  std::vector<KnownTag> known_;
  TagDetector detector_;
};

/// The image with the detections drawn: tags (id, outline), fitted silhouettes, names and confidences,
/// rejections in red, and the status line.
cv::Mat draw_overlay(const cv::Mat& bgr, const PerceptionResult& result);

}  // namespace stap::perception
