#pragma once

/// @file
/// Scenes and pixel checks shared by the stap_render tests.

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "stap_core/geometry.hpp"
#include "stap_core/snapshot.hpp"
#include "stap_render/render.hpp"

namespace stap::render::testing {

inline Pose pose_at(double x, double y, double z, double yaw = 0.0) {
  Pose pose;
  pose.position = Eigen::Vector3d(x, y, z);
  pose.orientation = yaw_quaternion(yaw);
  return pose;
}

/// A scene with every object kind: the table, four boxes, the hook and the rack, the arm at home.
inline WorldSnapshot every_kind_scene() {
  WorldSnapshot s;
  s.objects = {
      {"table", ObjectKind::kTable, ObjectState{pose_at(0.3, 0.0, -0.025)}},
      {"blue_box", ObjectKind::kBox, ObjectState::box_shaped(pose_at(0.5, 0.1, 0.053), {0.05, 0.05, 0.106})},
      {"red_box", ObjectKind::kBox, ObjectState::box_shaped(pose_at(0.65, -0.05, 0.059), {0.05, 0.05, 0.118})},
      {"yellow_box", ObjectKind::kBox, ObjectState::box_shaped(pose_at(0.75, 0.25, 0.033, 0.4), {0.057, 0.057, 0.066})},
      {"cyan_box", ObjectKind::kBox, ObjectState::box_shaped(pose_at(0.35, 0.3, 0.035), {0.058, 0.058, 0.07})},
      {"hook", ObjectKind::kHook, ObjectState::hook_shaped(pose_at(0.72, -0.08, 0.02), 0.2, 0.38, -1.0)},
      {"rack", ObjectKind::kRack, ObjectState::box_shaped(pose_at(0.44, -0.33, 0.16, M_PI / 2), {0.22, 0.32, 0.16})},
  };
  s.end_effector.position = Eigen::Vector3d(0.4, 0.0, 0.4);
  s.end_effector.orientation = top_down_quaternion(0.0);
  return s;
}

/// The pixel at a continuous pixel position (rounded to the nearest pixel centre).
inline cv::Vec3b pixel_at(const cv::Mat& image, const cv::Point2d& p) {
  return image.at<cv::Vec3b>(static_cast<int>(std::lround(p.y)), static_cast<int>(std::lround(p.x)));
}

/// True when `pixel` (BGR) looks like `color` as the renderer draws it: shaded by an intensity k in
/// [min_intensity, max_intensity] and possibly lightened toward white (highlights): p ≈ k·c + m·(255, 255, 255)
/// with m in [0, max_white], to within `tolerance` (Euclidean, 0..255 units).
inline bool has_color(const cv::Vec3b& pixel, const Color& color, double min_intensity = 0.4,
                      double max_intensity = 1.25, double tolerance = 28.0, double max_white = 0.5) {
  const double p[3] = {static_cast<double>(pixel[2]), static_cast<double>(pixel[1]), static_cast<double>(pixel[0])};
  const double c[3] = {static_cast<double>(color.r), static_cast<double>(color.g), static_cast<double>(color.b)};
  const double w = 255.0;
  auto residual = [&](double k, double m) {
    double r = 0.0;
    for (int i = 0; i < 3; ++i) r += (p[i] - k * c[i] - m * w) * (p[i] - k * c[i] - m * w);
    return std::sqrt(r);
  };
  double best = 1e300;
  // A small grid search is plenty for a test: k in steps of 0.01, m in steps of 0.02.
  for (double k = min_intensity; k <= max_intensity + 1e-9; k += 0.01) {
    for (double m = 0.0; m <= max_white + 1e-9; m += 0.02) best = std::min(best, residual(k, m));
  }
  return best <= tolerance;
}

inline std::string describe(const cv::Vec3b& pixel) {
  return "BGR(" + std::to_string(pixel[0]) + ", " + std::to_string(pixel[1]) + ", " + std::to_string(pixel[2]) + ")";
}

/// Pixels in `rect` that are clearly red (the failure colour), excluding nothing.
inline int count_red(const cv::Mat& image, const cv::Rect& rect) {
  int n = 0;
  const cv::Rect r = rect & cv::Rect(0, 0, image.cols, image.rows);
  for (int y = r.y; y < r.y + r.height; ++y) {
    for (int x = r.x; x < r.x + r.width; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (p[2] > 150 && p[1] < 90 && p[0] < 90) ++n;
    }
  }
  return n;
}

/// Pixels in `rect` that are clearly green (the success colour).
inline int count_green(const cv::Mat& image, const cv::Rect& rect) {
  int n = 0;
  const cv::Rect r = rect & cv::Rect(0, 0, image.cols, image.rows);
  for (int y = r.y; y < r.y + r.height; ++y) {
    for (int x = r.x; x < r.x + r.width; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (p[1] > 100 && p[2] < 90 && p[0] < 110 && p[1] > p[2] + 40) ++n;
    }
  }
  return n;
}

}  // namespace stap::render::testing
