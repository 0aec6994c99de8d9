#pragma once
// The camera's intrinsics in OpenCV's types, for calls into calib3d (private to the library).
#include <vector>

#include <opencv2/core.hpp>

#include "stap_perception/camera_model.hpp"

namespace stap::perception::detail {

inline cv::Matx33d camera_matrix(const PinholeCamera& camera) {
  const CameraInfo& i = camera.info();
  return cv::Matx33d(i.fx, 0, i.cx, 0, i.fy, i.cy, 0, 0, 1);
}

inline std::vector<double> distortion(const PinholeCamera& camera) {
  const auto& d = camera.info().distortion;
  return std::vector<double>(d.begin(), d.end());
}

}  // namespace stap::perception::detail
