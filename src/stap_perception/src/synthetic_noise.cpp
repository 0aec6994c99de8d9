// The synthetic camera's noise model: image degradations and a miscalibrated camera file.
#include <random>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stap_perception/synthetic_camera.hpp"

namespace stap::perception {

NoiseModel NoiseModel::none() {
  NoiseModel n;
  n.pixel_sigma = 0;
  n.blur_sigma = 0;
  n.exposure = 0;
  n.jpeg_quality = 0;
  n.focal_error = 0;
  n.position_error = 0;
  n.angle_error_deg = 0;
  return n;
}

double apply_image_noise(cv::Mat& bgr, const NoiseModel& noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 1);
  const double gain = 1.0 + noise.exposure * std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
  if (gain != 1.0) bgr.convertTo(bgr, -1, gain, 0);
  if (noise.blur_sigma > 0) cv::GaussianBlur(bgr, bgr, cv::Size(), noise.blur_sigma);
  if (noise.pixel_sigma > 0) {
    cv::Mat n(bgr.size(), CV_16SC3);
    cv::RNG cv_rng(rng());
    cv_rng.fill(n, cv::RNG::NORMAL, 0, noise.pixel_sigma);
    cv::Mat wide;
    bgr.convertTo(wide, CV_16SC3);
    wide += n;
    wide.convertTo(bgr, CV_8UC3);
  }
  if (noise.jpeg_quality > 0) {
    std::vector<uchar> buffer;
    cv::imencode(".jpg", bgr, buffer, {cv::IMWRITE_JPEG_QUALITY, noise.jpeg_quality});
    bgr = cv::imdecode(buffer, cv::IMREAD_COLOR);
  }
  return gain;
}

CameraInfo miscalibrate(const CameraInfo& camera, const NoiseModel& noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 0xD1B54A32D192ED03ull + 7);
  std::normal_distribution<double> normal;
  CameraInfo out = camera;
  const double focal = 1.0 + (std::uniform_int_distribution<int>(0, 1)(rng) ? 1.0 : -1.0) * noise.focal_error;
  out.fx *= focal;
  out.fy *= focal;
  out.projection(0, 0) *= focal;
  out.projection(1, 1) *= focal;
  const Eigen::Vector3d shift = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized() * noise.position_error;
  const Eigen::Vector3d axis = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
  out.parent_from_camera = Eigen::Translation3d(shift) * camera.parent_from_camera *
                           Eigen::AngleAxisd(noise.angle_error_deg * M_PI / 180.0, axis);
  return out;
}

}  // namespace stap::perception
