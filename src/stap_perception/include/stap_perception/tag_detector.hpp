#pragma once

/// @file
/// AprilTag detection with the C library Debian ships (libapriltag 3.3).
///
/// Corner order is the library's: seen in the tag's own bitmap (x right, y down), corners[0] is bottom-left,
/// then bottom-right, top-right, top-left; the corners are those of the black square of `size` metres, in OpenCV's
/// pixel convention (pixel centres at integer coordinates).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stap_perception/perception_config.hpp"

struct apriltag_family;
struct apriltag_detector;

namespace stap::perception {

/// One tag family of the library, created by name and destroyed with this object.
class TagFamily {
 public:
  /// `name`: "36h11" (apriltag_ros) or "tag36h11" (the library), likewise 16h5, 25h9, 36h10, Circle21h7,
  /// Circle49h12, Custom48h12, Standard41h12, Standard52h13.
  /// @throws stap::InvalidArgumentError naming the known families.
  explicit TagFamily(const std::string& name);
  ~TagFamily();
  TagFamily(const TagFamily&) = delete;
  TagFamily& operator=(const TagFamily&) = delete;

  ::apriltag_family* get() const { return family_; }
  /// The library's name, e.g. "tag36h11".
  const std::string& name() const { return name_; }
  /// Number of codes (valid ids are 0 .. size-1).
  int size() const;
  /// The tag's bitmap, one pixel per cell including the white border (10×10 for tag36h11), 0 black, 255 white.
  /// @throws stap::InvalidArgumentError for an id outside the family.
  cv::Mat bitmap(int id) const;
  /// Cells across the black square (8 for tag36h11): the part of bitmap() that `size` measures.
  int width_at_border() const;

 private:
  ::apriltag_family* family_ = nullptr;
  std::string name_;
  void (*destroy_)(::apriltag_family*) = nullptr;
};

struct TagDetection {
  int id = -1;
  int hamming = 0;
  double decision_margin = 0.0;
  std::array<Eigen::Vector2d, 4> corners;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  /// Shortest edge between adjacent corners [px].
  double min_edge() const;
};

class TagDetector {
 public:
  /// @throws stap::InvalidArgumentError for an unknown family.
  explicit TagDetector(const AprilTagConfig& config);
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  /// Tags in an 8-bit grey image (CV_8UC1, any stride), hamming ≤ max_hamming, sorted by id.
  /// @throws stap::InvalidArgumentError for another image type.
  std::vector<TagDetection> detect(const cv::Mat& gray) const;

  const TagFamily& family() const { return *family_; }

 private:
  std::unique_ptr<TagFamily> family_;
  ::apriltag_detector* detector_ = nullptr;
  int max_hamming_ = 0;
};

}  // namespace stap::perception
