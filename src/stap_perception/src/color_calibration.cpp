#include "stap_perception/color_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "stap_core/errors.hpp"
#include "stap_perception/color_segmentation.hpp"

namespace stap::perception {

namespace {

int percentile(std::vector<int> v, double q) {
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

void check(const cv::Mat& bgr, const cv::Mat& labels) {
  if (bgr.type() != CV_8UC3 || labels.type() != CV_8UC1 || bgr.size() != labels.size()) {
    throw InvalidArgumentError("calibration needs an 8-bit BGR image and an 8-bit label image of the same size");
  }
}

}  // namespace

BoxColorConfig calibrate_color(const cv::Mat& bgr, const cv::Mat& labels, int label, const std::string& name,
                               const CalibrationOptions& options) {
  check(bgr, labels);
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  std::vector<int> h, hs, s, v;
  for (int r = 0; r < hsv.rows; ++r) {
    for (int c = 0; c < hsv.cols; ++c) {
      if (labels.at<uchar>(r, c) != label) continue;
      const cv::Vec3b p = hsv.at<cv::Vec3b>(r, c);
      h.push_back(p[0]);
      hs.push_back((p[0] + 90) % 180);  // the same hues seen from the other side of the circle
      s.push_back(p[1]);
      v.push_back(p[2]);
    }
  }
  if (h.empty()) throw InvalidArgumentError("no pixel has label " + std::to_string(label) + " (" + name + ")");
  BoxColorConfig out;
  out.name = name;
  const int lo = percentile(h, options.tail), hi = percentile(h, 1 - options.tail);
  const int slo = percentile(hs, options.tail), shi = percentile(hs, 1 - options.tail);
  int h0 = lo, h1 = hi;
  if (shi - slo < hi - lo) {  // narrower across 0/180: a red
    h0 = (slo + 90) % 180;
    h1 = (shi + 90) % 180;
  }
  out.hsv_min[0] = ((h0 - options.hue_margin) % 180 + 180) % 180;
  out.hsv_max[0] = (h1 + options.hue_margin) % 180;
  out.hsv_min[1] = std::max(0, percentile(s, options.tail) - options.saturation_margin);
  out.hsv_min[2] = std::max(0, static_cast<int>(options.value_factor * percentile(v, options.tail)));
  out.hsv_max[1] = 255;
  out.hsv_max[2] = 255;
  return out;
}

ThresholdQuality threshold_quality(const cv::Mat& bgr, const cv::Mat& labels, int label, const BoxColorConfig& color) {
  check(bgr, labels);
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const cv::Mat in = threshold_hsv(hsv, color);
  const cv::Mat own = labels == label;
  const double own_n = cv::countNonZero(own), other_n = static_cast<double>(own.total()) - own_n;
  ThresholdQuality q;
  q.own = own_n > 0 ? cv::countNonZero(in & own) / own_n : 0.0;
  q.others = other_n > 0 ? cv::countNonZero(in & ~own) / other_n : 0.0;
  return q;
}

}  // namespace stap::perception
