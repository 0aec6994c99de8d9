#include "stap_perception/color_segmentation.hpp"

#include <opencv2/imgproc.hpp>

#include "stap_core/errors.hpp"

namespace stap::perception {

cv::Mat threshold_hsv(const cv::Mat& hsv, const BoxColorConfig& c) {
  cv::Mat mask;
  const int h0 = c.hsv_min[0], h1 = c.hsv_max[0];
  if (h0 <= h1) {
    cv::inRange(hsv, cv::Scalar(h0, c.hsv_min[1], c.hsv_min[2]), cv::Scalar(h1, c.hsv_max[1], c.hsv_max[2]), mask);
  } else {
    cv::Mat high;
    cv::inRange(hsv, cv::Scalar(h0, c.hsv_min[1], c.hsv_min[2]), cv::Scalar(179, c.hsv_max[1], c.hsv_max[2]), high);
    cv::inRange(hsv, cv::Scalar(0, c.hsv_min[1], c.hsv_min[2]), cv::Scalar(h1, c.hsv_max[1], c.hsv_max[2]), mask);
    mask |= high;
  }
  return mask;
}

ColorBlob blob_of_mask(const cv::Mat& mask, const std::string& name, int max_outline) {
  ColorBlob blob;
  blob.name = name;
  const cv::Moments m = cv::moments(mask, true);
  blob.pixels = static_cast<int>(m.m00);
  if (blob.pixels == 0) return blob;
  blob.centroid = Eigen::Vector2d(m.m10 / m.m00, m.m01 / m.m00);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<cv::Point> all;
  for (const auto& c : contours) all.insert(all.end(), c.begin(), c.end());
  blob.bbox = cv::boundingRect(all);
  const std::size_t step = std::max<std::size_t>(1, (all.size() + max_outline - 1) / max_outline);
  for (std::size_t i = 0; i < all.size(); i += step) blob.outline.emplace_back(all[i].x, all[i].y);
  return blob;
}

std::vector<ColorBlob> segment_boxes(const cv::Mat& bgr, const PerceptionConfig& config) {
  if (bgr.type() != CV_8UC3) throw InvalidArgumentError("box segmentation needs an 8-bit BGR image");
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const int k = config.fit.open_kernel;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
  std::vector<ColorBlob> out;
  for (const BoxColorConfig& color : config.boxes) {
    cv::Mat mask = threshold_hsv(hsv, color);
    if (k > 1) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
    if (cv::countNonZero(mask) < config.fit.min_pixels) continue;
    // Keep the components that carry the box; specks left by noise would bend the outline.
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    int largest = 0;
    for (int i = 1; i < n; ++i) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
    for (int i = 1; i < n; ++i) {
      if (stats.at<int>(i, cv::CC_STAT_AREA) < std::max(config.fit.min_pixels / 4, largest / 10)) mask.setTo(0, labels == i);
    }
    ColorBlob blob = blob_of_mask(mask, color.name);
    if (blob.pixels >= config.fit.min_pixels) out.push_back(std::move(blob));
  }
  return out;
}

}  // namespace stap::perception
