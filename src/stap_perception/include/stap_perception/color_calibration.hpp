#pragma once

/// @file
/// HSV thresholds from a labelled image: the pixels of one label give a hue interval (the shortest circular
/// interval holding all but `tail` of them at each end, so red wraps around 180) and saturation and value
/// floors, widened by margins that leave room for exposure changes and shading.

#include <string>

#include <opencv2/core.hpp>

#include "stap_perception/perception_config.hpp"

namespace stap::perception {

struct CalibrationOptions {
  double tail = 0.01;        ///< share of a label's pixels left out at each end of every channel
  int hue_margin = 4;        ///< added on both sides of the hue interval (OpenCV hue units, 0..179)
  int saturation_margin = 30;
  double value_factor = 0.6; ///< the value floor is this fraction of the label's low value percentile
};

/// Thresholds for the pixels of `labels` (CV_8UC1, same size as `bgr`) equal to `label`, named `name`; the size
/// is left at its default. @throws stap::InvalidArgumentError if the images do not match or no pixel has the label.
BoxColorConfig calibrate_color(const cv::Mat& bgr, const cv::Mat& labels, int label, const std::string& name,
                               const CalibrationOptions& options = {});

/// Share of the pixels of other labels (and unlabelled ones) inside `color`'s thresholds, and share of the
/// label's own pixels inside them: what the calibration command reports next to each threshold.
struct ThresholdQuality {
  double own = 0.0;
  double others = 0.0;
};
ThresholdQuality threshold_quality(const cv::Mat& bgr, const cv::Mat& labels, int label, const BoxColorConfig& color);

}  // namespace stap::perception
