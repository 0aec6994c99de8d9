#pragma once

/// @file
/// Colour segmentation of the boxes: one HSV threshold per box (OpenCV's HSV: H in [0, 180)), a small opening
/// against speckle, and the blob's evidence (pixel count, bounding box, centroid, outline).

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stap_perception/perception_config.hpp"

namespace stap::perception {

struct ColorBlob {
  std::string name;
  int pixels = 0;
  cv::Rect bbox;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  /// Outline pixels of every component (pixel centres on the blob's outer boundary), subsampled.
  std::vector<Eigen::Vector2d> outline;
};

/// The pixels of an HSV image inside `color`'s thresholds (255), hue wrapping when hsv_min[0] > hsv_max[0].
cv::Mat threshold_hsv(const cv::Mat& hsv, const BoxColorConfig& color);

/// Blobs of every configured box colour in a BGR image with at least fit.min_pixels pixels (others: not seen).
/// @throws stap::InvalidArgumentError if the image is not 8-bit BGR.
std::vector<ColorBlob> segment_boxes(const cv::Mat& bgr, const PerceptionConfig& config);

/// The blob of one mask (all components, outline subsampled to at most `max_outline` points).
ColorBlob blob_of_mask(const cv::Mat& mask, const std::string& name, int max_outline = 160);

}  // namespace stap::perception
