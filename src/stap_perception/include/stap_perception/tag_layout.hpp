#pragma once

/// @file
/// The known tags as geometry: for every configured tag frame, its id, size, the object it is mounted on and
/// its four corners in that object's frame (in the detector's corner order, tag_detector.hpp).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stap_perception/perception_config.hpp"

namespace stap::perception {

struct KnownTag {
  int id = -1;
  std::string frame;
  double size = 0.0;
  /// "table" (fixed in the world frame) or the object carrying it.
  std::string object;
  /// Centre and corners in the object's frame (the world frame for table tags), face up.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  std::array<Eigen::Vector3d, 4> corners;
};

/// Corners of a face-up tag of edge `size` centred at `center`, its bitmap's rightward axis at `yaw`:
/// bottom-left, bottom-right, top-right, top-left of the bitmap (the detector's order).
std::array<Eigen::Vector3d, 4> face_up_tag_corners(const Eigen::Vector3d& center, double yaw, double size);

/// Every tag of the config that has a mount (tags without one are detected but not used).
/// @throws stap::ConfigError as validate().
std::vector<KnownTag> known_tags(const PerceptionConfig& config);

/// The known tag with `id`, or nullptr.
const KnownTag* find_tag(const std::vector<KnownTag>& tags, int id);

}  // namespace stap::perception
