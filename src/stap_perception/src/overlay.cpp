#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "stap_perception/perception.hpp"

namespace stap::perception {

namespace {
cv::Point pt(const Eigen::Vector2d& p) { return cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))); }

void polyline(cv::Mat& image, const std::vector<Eigen::Vector2d>& points, const cv::Scalar& color, bool closed) {
  std::vector<cv::Point> p;
  for (const auto& q : points) p.push_back(pt(q));
  if (p.size() > 1) cv::polylines(image, p, closed, color, 1, cv::LINE_AA);
}

void label(cv::Mat& image, const std::string& text, cv::Point at, const cv::Scalar& color) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.4, color, 1, cv::LINE_AA);
}
}  // namespace

cv::Mat draw_overlay(const cv::Mat& bgr, const PerceptionResult& result) {
  cv::Mat out = bgr.clone();
  for (const TagDetection& t : result.tags) {
    std::vector<Eigen::Vector2d> corners(t.corners.begin(), t.corners.end());
    polyline(out, corners, cv::Scalar(0, 200, 0), true);
    cv::circle(out, pt(t.corners[0]), 2, cv::Scalar(0, 0, 255), cv::FILLED);
    label(out, std::to_string(t.id), pt(t.center), cv::Scalar(0, 120, 0));
  }
  for (const PerceivedObject& o : result.objects) {
    if (o.object.kind == ObjectKind::kTable) continue;
    polyline(out, o.evidence.outline, cv::Scalar(255, 0, 255), true);
    char text[96];
    std::snprintf(text, sizeof text, "%s %.2f (%.3f, %.3f)", o.object.name.c_str(), o.confidence,
                  o.object.state.pose.position.x(), o.object.state.pose.position.y());
    label(out, text, pt(o.evidence.centroid) + cv::Point(-30, -12), cv::Scalar(120, 0, 120));
  }
  for (const RejectedObject& r : result.rejected) {
    polyline(out, r.evidence.outline, cv::Scalar(0, 0, 255), true);
    label(out, r.name + ": rejected", pt(r.evidence.centroid), cv::Scalar(0, 0, 220));
  }
  char status[160];
  std::snprintf(status, sizeof status, "%s  table tags %zu (%.2f px)  objects %zu  rejected %zu  %.1f ms",
                to_string(result.status), result.table_tags.size(), result.table_rms_px, result.objects.size(),
                result.rejected.size(), 1e3 * result.seconds);
  label(out, status, cv::Point(6, 16), result.status == PerceptionStatus::kOk ? cv::Scalar(0, 0, 0) : cv::Scalar(0, 0, 220));
  return out;
}

}  // namespace stap::perception
