#include "stap_perception/tag_pose.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "cv_camera.hpp"

namespace stap::perception {

namespace {

Eigen::Isometry3d from_rvec_tvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  cv::cv2eigen(cv::Mat(r), rotation);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = rotation;
  out.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return out;
}

std::vector<cv::Point2d> to_cv(const TagDetection& tag) {
  std::vector<cv::Point2d> out;
  for (const auto& c : tag.corners) out.emplace_back(c.x(), c.y());
  return out;
}

double reprojection_rms(const PinholeCamera& camera, const Eigen::Isometry3d& camera_from_points,
                        const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector2d>& pixels) {
  double sum = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto p = camera.project(camera_from_points * points[i]);
    sum += p ? (*p - pixels[i]).squaredNorm() : 1e6;
  }
  return points.empty() ? 0.0 : std::sqrt(sum / points.size());
}

}  // namespace

Eigen::Isometry3d camera_from_tag(const PinholeCamera& camera, const TagDetection& tag, double size) {
  const double h = 0.5 * size;
  // The library's object points for corners 0..3 (tag frame x right, y down).
  const std::vector<cv::Point3d> object{{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  cv::Mat rvec, tvec;
  cv::solvePnP(object, to_cv(tag), detail::camera_matrix(camera), detail::distortion(camera), rvec, tvec, false,
               cv::SOLVEPNP_IPPE_SQUARE);
  return from_rvec_tvec(rvec, tvec);
}

Eigen::Isometry3d object_from_tag(const KnownTag& known) {
  // Face up: the tag's x is the bitmap's right, its y the bitmap's down, its z into the tag (downwards).
  const Eigen::Vector3d right(std::cos(known.yaw), std::sin(known.yaw), 0.0);
  const Eigen::Vector3d up(-std::sin(known.yaw), std::cos(known.yaw), 0.0);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear().col(0) = right;
  out.linear().col(1) = -up;
  out.linear().col(2) = Eigen::Vector3d(0, 0, -1);
  out.translation() = known.center;
  return out;
}

std::optional<CameraPoseEstimate> estimate_camera_pose(const PinholeCamera& camera,
                                                       const std::vector<TagDetection>& detections,
                                                       const std::vector<KnownTag>& known) {
  std::vector<cv::Point3d> world;
  std::vector<cv::Point2d> pixels;
  std::vector<Eigen::Vector3d> world_e;
  std::vector<Eigen::Vector2d> pixels_e;
  CameraPoseEstimate estimate;
  const TagDetection* largest = nullptr;
  const KnownTag* largest_known = nullptr;
  for (const TagDetection& d : detections) {
    const KnownTag* k = find_tag(known, d.id);
    if (!k || k->object != "table") continue;
    estimate.tag_ids.push_back(d.id);
    for (int i = 0; i < 4; ++i) {
      world.emplace_back(k->corners[i].x(), k->corners[i].y(), k->corners[i].z());
      pixels.emplace_back(d.corners[i].x(), d.corners[i].y());
      world_e.push_back(k->corners[i]);
      pixels_e.push_back(d.corners[i]);
    }
    if (!largest || d.min_edge() > largest->min_edge()) {
      largest = &d;
      largest_known = k;
    }
  }
  if (!largest) return std::nullopt;
  // First guess from the largest tag alone (IPPE has no local minima for a square), then all corners.
  const Eigen::Isometry3d guess =
      camera_from_tag(camera, *largest, largest_known->size) * object_from_tag(*largest_known).inverse();
  cv::Mat rvec, tvec;
  cv::Mat r;
  cv::eigen2cv(Eigen::Matrix3d(guess.linear()), r);
  cv::Rodrigues(r, rvec);
  tvec = (cv::Mat_<double>(3, 1) << guess.translation().x(), guess.translation().y(), guess.translation().z());
  Eigen::Isometry3d camera_from_world = guess;
  if (world.size() > 4) {
    cv::solvePnP(world, pixels, detail::camera_matrix(camera), detail::distortion(camera), rvec, tvec, true,
                 cv::SOLVEPNP_ITERATIVE);
    camera_from_world = from_rvec_tvec(rvec, tvec);
  }
  estimate.world_from_camera = camera_from_world.inverse();
  estimate.rms_px = reprojection_rms(camera, camera_from_world, world_e, pixels_e);
  return estimate;
}

}  // namespace stap::perception
