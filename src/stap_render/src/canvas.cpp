#include "canvas.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace stap::render::detail {

namespace {

constexpr int kShift = 4;  // sub-pixel bits of OpenCV's drawing functions
constexpr double kOne = 1 << kShift;
constexpr double kLimit = 1e5;  // pixel coordinates are clamped to ±kLimit so the fixed-point ints never overflow

cv::Point fixed(const cv::Point2d& p, const cv::Point& origin) {
  const double x = std::clamp(p.x - origin.x, -kLimit, kLimit);
  const double y = std::clamp(p.y - origin.y, -kLimit, kLimit);
  return {static_cast<int>(std::lround(x * kOne)), static_cast<int>(std::lround(y * kOne))};
}

std::vector<cv::Point> fixed(const std::vector<cv::Point2d>& points, const cv::Point& origin) {
  std::vector<cv::Point> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(fixed(p, origin));
  return out;
}

bool finite(const cv::Point2d& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

bool all_finite(const std::vector<cv::Point2d>& points) {
  return std::all_of(points.begin(), points.end(), [](const cv::Point2d& p) { return finite(p); });
}

int thickness(double width) { return std::max(1, static_cast<int>(std::lround(width))); }

// The sub-image of `clip` (clamped to the image) and its origin.
bool region(cv::Mat& image, const cv::Rect& clip, cv::Mat* roi, cv::Point* origin) {
  const cv::Rect r = clip & cv::Rect(0, 0, image.cols, image.rows);
  if (r.empty()) return false;
  *roi = image(r);
  *origin = r.tl();
  return true;
}

void draw_stroke(cv::Mat& roi, const cv::Point& origin, const Stroke& stroke) {
  if (stroke.points.empty() || !all_finite(stroke.points)) return;
  const std::vector<cv::Point> pts = fixed(stroke.points, origin);
  if (stroke.kind == Stroke::kFill) {
    if (pts.size() < 3) return;
    const cv::Point* data = pts.data();
    const int n = static_cast<int>(pts.size());
    cv::fillPoly(roi, &data, &n, 1, stroke.color, cv::LINE_AA, kShift);
  } else {
    if (pts.size() == 1) {
      cv::circle(roi, pts[0], static_cast<int>(std::lround(0.5 * stroke.width * kOne)), stroke.color, cv::FILLED,
                 cv::LINE_AA, kShift);
      return;
    }
    cv::polylines(roi, pts, stroke.closed, stroke.color, thickness(stroke.width), cv::LINE_AA, kShift);
  }
}

}  // namespace

cv::Rect2d DrawItem::bounds() const {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& s : strokes) {
    for (const auto& p : s.points) {
      if (!finite(p)) continue;
      x0 = std::min(x0, p.x);
      y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x);
      y1 = std::max(y1, p.y);
    }
  }
  if (x1 < x0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

void draw_item(cv::Mat& image, const cv::Rect& clip, const DrawItem& item) {
  cv::Mat roi;
  cv::Point origin;
  if (!region(image, clip, &roi, &origin)) return;
  if (item.alpha >= 1.0) {
    for (const auto& s : item.strokes) draw_stroke(roi, origin, s);
    return;
  }
  if (item.alpha <= 0.0) return;
  // Translucent: draw on a copy of the item's bounding box, then blend it back once.
  double margin = 2.0;
  for (const auto& s : item.strokes) margin = std::max(margin, s.width + 2.0);
  const cv::Rect2d b = item.bounds();
  const cv::Rect box(static_cast<int>(std::floor(b.x - margin)), static_cast<int>(std::floor(b.y - margin)),
                     static_cast<int>(std::ceil(b.width + 2 * margin)) + 1,
                     static_cast<int>(std::ceil(b.height + 2 * margin)) + 1);
  const cv::Rect area = box & cv::Rect(origin, roi.size());
  if (area.empty()) return;
  cv::Mat target = image(area);
  cv::Mat layer = target.clone();
  for (const auto& s : item.strokes) draw_stroke(layer, area.tl(), s);
  cv::addWeighted(layer, item.alpha, target, 1.0 - item.alpha, 0.0, target);
}

void draw_items(cv::Mat& image, const cv::Rect& clip, std::vector<DrawItem> items) {
  std::stable_sort(items.begin(), items.end(), [](const DrawItem& a, const DrawItem& b) {
    if (a.layer != b.layer) return a.layer < b.layer;
    return a.depth > b.depth;
  });
  for (const auto& item : items) draw_item(image, clip, item);
}

void draw_group(cv::Mat& image, const cv::Rect& clip, std::vector<DrawItem> items, double alpha) {
  const cv::Rect r = clip & cv::Rect(0, 0, image.cols, image.rows);
  if (r.empty() || items.empty() || alpha <= 0.0) return;
  for (auto& item : items) item.alpha = 1.0;
  if (alpha >= 1.0) {
    draw_items(image, clip, std::move(items));
    return;
  }
  cv::Mat target = image(r);
  cv::Mat layer = target.clone();
  draw_items(layer, cv::Rect(0, 0, layer.cols, layer.rows), [&] {
    // The layer's pixel (0, 0) is the image's r.tl(): move the items there.
    for (auto& item : items) {
      for (auto& stroke : item.strokes) {
        for (auto& p : stroke.points) p -= cv::Point2d(r.x, r.y);
      }
    }
    return std::move(items);
  }());
  cv::addWeighted(layer, alpha, target, 1.0 - alpha, 0.0, target);
}

void fill_polygon(cv::Mat& image, const cv::Rect& clip, const std::vector<cv::Point2d>& points,
                  const cv::Scalar& color) {
  cv::Mat roi;
  cv::Point origin;
  if (!region(image, clip, &roi, &origin)) return;
  draw_stroke(roi, origin, Stroke{Stroke::kFill, points, color, 1.0, true});
}

void draw_polyline(cv::Mat& image, const cv::Rect& clip, const std::vector<cv::Point2d>& points, bool closed,
                   const cv::Scalar& color, double width) {
  cv::Mat roi;
  cv::Point origin;
  if (!region(image, clip, &roi, &origin)) return;
  draw_stroke(roi, origin, Stroke{Stroke::kPolyline, points, color, width, closed});
}

void draw_line(cv::Mat& image, const cv::Rect& clip, const cv::Point2d& a, const cv::Point2d& b,
               const cv::Scalar& color, double width) {
  draw_polyline(image, clip, {a, b}, false, color, width);
}

void draw_dashed(cv::Mat& image, const cv::Rect& clip, const std::vector<cv::Point2d>& points, const cv::Scalar& color,
                 double width, double dash, double gap) {
  if (points.size() < 2 || dash <= 0.0) return;
  double phase = 0.0;  // distance into the current dash+gap period
  const double period = dash + gap;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const cv::Point2d a = points[i], b = points[i + 1];
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    if (!std::isfinite(length) || length <= 0.0) continue;
    double s = 0.0;
    while (s < length) {
      const double in_period = std::fmod(phase + s, period);
      const double step = in_period < dash ? dash - in_period : period - in_period;
      const double e = std::min(length, s + step);
      if (in_period < dash) {
        draw_line(image, clip, a + (b - a) * (s / length), a + (b - a) * (e / length), color, width);
      }
      s = e;
    }
    phase = std::fmod(phase + length, period);
  }
}

void draw_disc(cv::Mat& image, const cv::Rect& clip, const cv::Point2d& centre, double radius,
               const cv::Scalar& color) {
  fill_polygon(image, clip, circle_points(centre, radius, std::clamp(static_cast<int>(radius * 2), 12, 64)), color);
}

void draw_circle(cv::Mat& image, const cv::Rect& clip, const cv::Point2d& centre, double radius,
                 const cv::Scalar& color, double width) {
  draw_polyline(image, clip, circle_points(centre, radius, std::clamp(static_cast<int>(radius * 2), 12, 64)), true,
                color, width);
}

void draw_arrow(cv::Mat& image, const cv::Rect& clip, const cv::Point2d& from, const cv::Point2d& to,
                const cv::Scalar& color, double width, double head_length) {
  draw_line(image, clip, from, to, color, width);
  const cv::Point2d d = to - from;
  const double n = std::hypot(d.x, d.y);
  if (!(n > 1e-9)) return;
  const cv::Point2d u = d / n, v(-u.y, u.x);
  const double h = std::min(head_length, 0.6 * n);
  fill_polygon(image, clip, {to, to - u * h + v * (0.45 * h), to - u * h - v * (0.45 * h)}, color);
}

void blend_rect(cv::Mat& image, const cv::Rect& rect, const cv::Scalar& color, double alpha) {
  const cv::Rect r = rect & cv::Rect(0, 0, image.cols, image.rows);
  if (r.empty()) return;
  cv::Mat target = image(r);
  cv::Mat solid(target.size(), target.type(), color);
  cv::addWeighted(solid, alpha, target, 1.0 - alpha, 0.0, target);
}

std::vector<cv::Point2d> circle_points(const cv::Point2d& centre, double radius, int n) {
  std::vector<cv::Point2d> points;
  points.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    points.emplace_back(centre.x + radius * std::cos(a), centre.y - radius * std::sin(a));
  }
  return points;
}

std::vector<cv::Point2d> convex_hull(const std::vector<cv::Point2d>& points) {
  std::vector<cv::Point2f> in;
  in.reserve(points.size());
  for (const auto& p : points) {
    if (finite(p)) in.emplace_back(static_cast<float>(std::clamp(p.x, -kLimit, kLimit)),
                                   static_cast<float>(std::clamp(p.y, -kLimit, kLimit)));
  }
  if (in.size() < 3) return std::vector<cv::Point2d>(in.begin(), in.end());
  std::vector<cv::Point2f> hull;
  cv::convexHull(in, hull);
  return std::vector<cv::Point2d>(hull.begin(), hull.end());
}

std::string ascii_only(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(static_cast<char>(c));
    } else if (c >= 0xc0) {
      // One '?' per UTF-8 sequence: skip its continuation bytes.
      out.push_back('?');
      while (i + 1 < text.size() && (static_cast<unsigned char>(text[i + 1]) & 0xc0) == 0x80) ++i;
    } else if (c == '\t') {
      out.push_back(' ');
    } else {
      out.push_back('?');
    }
  }
  return out;
}

FittedText fit_text(const std::string& text, double max_width, double scale, double min_scale, int thickness) {
  FittedText fitted;
  fitted.text = ascii_only(text);
  fitted.scale = scale;
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  fitted.size = cv::getTextSize(fitted.text, font, fitted.scale, thickness, &fitted.baseline);
  if (fitted.size.width <= max_width) return fitted;
  fitted.scale = std::max(min_scale, scale * max_width / std::max(1, fitted.size.width));
  fitted.size = cv::getTextSize(fitted.text, font, fitted.scale, thickness, &fitted.baseline);
  if (fitted.size.width <= max_width) return fitted;
  // Still too long: cut characters until "<prefix>..." fits (binary search on the prefix length).
  size_t lo = 0, hi = fitted.text.size();
  while (lo < hi) {
    const size_t mid = (lo + hi + 1) / 2;
    const cv::Size s = cv::getTextSize(fitted.text.substr(0, mid) + "...", font, fitted.scale, thickness, nullptr);
    if (s.width <= max_width) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  fitted.text = fitted.text.substr(0, lo) + "...";
  fitted.size = cv::getTextSize(fitted.text, font, fitted.scale, thickness, &fitted.baseline);
  return fitted;
}

void put_text(cv::Mat& image, const cv::Rect& clip, const FittedText& text, const cv::Point& origin,
              const cv::Scalar& color, int thickness) {
  cv::Mat roi;
  cv::Point tl;
  if (!region(image, clip, &roi, &tl)) return;
  cv::putText(roi, text.text, origin - tl, cv::FONT_HERSHEY_SIMPLEX, text.scale, color, thickness, cv::LINE_AA);
}

FittedText put_text(cv::Mat& image, const cv::Rect& clip, const std::string& text, const cv::Point& origin,
                    double scale, const cv::Scalar& color, int thickness, double max_width, double min_scale) {
  FittedText fitted = fit_text(text, max_width, scale, min_scale, thickness);
  put_text(image, clip, fitted, origin, color, thickness);
  return fitted;
}

cv::Scalar shade(const Color& c, double intensity) {
  auto channel = [intensity](std::uint8_t v) { return std::clamp(v * intensity, 0.0, 255.0); };
  return cv::Scalar(channel(c.b), channel(c.g), channel(c.r));
}

cv::Scalar mix(const Color& a, const Color& b, double t) {
  auto channel = [t](std::uint8_t x, std::uint8_t y) { return std::clamp(x + (y - x) * t, 0.0, 255.0); };
  return cv::Scalar(channel(a.b, b.b), channel(a.g, b.g), channel(a.r, b.r));
}

}  // namespace stap::render::detail
