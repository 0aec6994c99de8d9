// The camera model against OpenCV's projectPoints, its back-projection, and the camera YAML.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include <opencv2/calib3d.hpp>

#include "stap_core/errors.hpp"
#include "stap_perception/camera_model.hpp"

namespace stap::perception {
namespace {

CameraInfo distorted_camera() {
  CameraInfo c;
  c.fx = 612.5;
  c.fy = 609.0;
  c.cx = 321.2;
  c.cy = 238.7;
  c.distortion = {-0.21, 0.07, 0.0012, -0.0008, -0.01};
  return c;
}

TEST(CameraModel, ProjectsAsOpenCvProjectPoints) {
  const PinholeCamera camera(distorted_camera());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-0.5, 0.5), z(0.4, 2.0);
  std::vector<cv::Point3d> points;
  for (int i = 0; i < 200; ++i) points.emplace_back(xy(rng), xy(rng) * 0.8, z(rng));
  const auto& i = camera.info();
  const cv::Matx33d k(i.fx, 0, i.cx, 0, i.fy, i.cy, 0, 0, 1);
  std::vector<double> d(i.distortion.begin(), i.distortion.end());
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, d, expected);
  for (std::size_t n = 0; n < points.size(); ++n) {
    const auto p = camera.project(Eigen::Vector3d(points[n].x, points[n].y, points[n].z));
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->x(), expected[n].x, 1e-6);
    EXPECT_NEAR(p->y(), expected[n].y, 1e-6);
    // Back-projection inverts it.
    const Eigen::Vector3d ray = camera.ray(*p);
    const Eigen::Vector3d truth = Eigen::Vector3d(points[n].x, points[n].y, points[n].z).normalized();
    EXPECT_LT((ray - truth).norm(), 1e-7);
  }
  EXPECT_FALSE(camera.project(Eigen::Vector3d(0, 0, -1)));
}

TEST(CameraModel, YamlRoundTripIsExact) {
  CameraInfo c = distorted_camera();
  c.parent_from_camera = Eigen::Translation3d(1.2, -0.1, 1.0) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const CameraInfo back = parse_camera_info(camera_info_to_yaml(c));
  EXPECT_EQ(back.width, c.width);
  EXPECT_DOUBLE_EQ(back.fx, c.fx);
  EXPECT_DOUBLE_EQ(back.cy, c.cy);
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(back.distortion[k], c.distortion[k]);
  EXPECT_TRUE(back.parent_from_camera.isApprox(c.parent_from_camera, 1e-12));
}

std::string camera_yaml(const std::string& fx) {
  return "image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [" + fx +
         ", 0, 320, 0, 600, 240, 0, 0, 1]}\n";
}

TEST(CameraModel, NonPositiveFocalLengthIsNamed) {
  EXPECT_NO_THROW(parse_camera_info(camera_yaml("600")));
  try {
    parse_camera_info(camera_yaml("-600"), "cam.yaml");
    FAIL() << "accepted a negative focal length";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "camera_matrix.data[0]");
    EXPECT_NE(std::string(e.what()).find("focal length fx must be positive"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cam.yaml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_camera_info(camera_yaml("0")), ConfigError);
}

TEST(CameraModel, BadFilesAreNamed) {
  EXPECT_THROW(load_camera_info("/nonexistent/camera.yaml"), ConfigError);
  EXPECT_THROW(parse_camera_info("image_width: 640\n"), ConfigError);  // no height, no matrix
  EXPECT_THROW(parse_camera_info("image_width: 640\nimage_height: 480\ncamera_matrix: {data: [1, 2]}\n"), ConfigError);
  EXPECT_THROW(parse_camera_info("[1, 2"), ConfigError);
  CameraInfo bad;
  bad.fy = -1;
  EXPECT_THROW(PinholeCamera{bad}, InvalidArgumentError);
}

TEST(CameraModel, RayMeetsTheTablePlane) {
  CameraInfo c;
  c.parent_from_camera = Eigen::Translation3d(0.5, 0, 1.0) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  const PinholeCamera camera(c);
  const auto hit = intersect_horizontal_plane(camera, c.parent_from_camera, Eigen::Vector2d(c.cx, c.cy), 0.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->x(), 0.5, 1e-9);
  EXPECT_NEAR(hit->z(), 0.0, 1e-9);
  EXPECT_FALSE(intersect_horizontal_plane(camera, c.parent_from_camera, Eigen::Vector2d(c.cx, c.cy), 2.0));
}

}  // namespace
}  // namespace stap::perception
