#pragma once

/// @file
/// Internal: 2-D drawing on OpenCV images with anti-aliasing and sub-pixel coordinates, painter's-algorithm draw
/// items, and text fitting. All points are image pixels (pixel centres at integers).

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stap_render/render.hpp"

namespace stap::render::detail {

/// One 2-D drawing operation.
struct Stroke {
  enum Kind {
    kFill,      ///< filled polygon
    kPolyline,  ///< open or closed polyline of `width` pixels
  };
  Kind kind = kFill;
  std::vector<cv::Point2d> points;
  cv::Scalar color;
  double width = 1.0;
  bool closed = true;
};

/// What one shape (a box, a cylinder, a link capsule, ...) draws: strokes in order, at one depth.
struct DrawItem {
  /// Lower layers are drawn first (0 = table, 1 = objects and arm, 2 = ghosts); within a layer, far to near.
  int layer = 1;
  double depth = 0.0;
  /// Opacity of the whole item, blended once (so its own strokes do not show through each other).
  double alpha = 1.0;
  /// Index of the labelled thing this item belongs to (scene object index), or −1.
  int owner = -1;
  /// Items of one group (≥ 0) with alpha < 1 are drawn opaque onto a layer that is blended once, so a
  /// translucent arm shows as one silhouette instead of a stack of overlapping translucent links.
  int group = -1;
  std::vector<Stroke> strokes;

  /// Bounding box of the strokes' points (widths not included); empty when there are none.
  cv::Rect2d bounds() const;
};

/// Sorts `items` (layer, then far to near; stable) and draws them into `image`, clipped to `clip`.
void draw_items(cv::Mat& image, const cv::Rect& clip, std::vector<DrawItem> items);
/// Draws `items` (sorted as draw_items, their own alpha ignored) opaque onto a copy of `clip`, then blends that
/// copy over the image with opacity `alpha`.
void draw_group(cv::Mat& image, const cv::Rect& clip, std::vector<DrawItem> items, double alpha);
/// Draws one item, blending it with opacity item.alpha.
void draw_item(cv::Mat& image, const cv::Rect& clip, const DrawItem& item);

// Anti-aliased primitives with sub-pixel positions, clipped to `clip` (a rectangle of `image`).
void fill_polygon(cv::Mat& image, const cv::Rect& clip, const std::vector<cv::Point2d>& points,
                  const cv::Scalar& color);
void draw_polyline(cv::Mat& image, const cv::Rect& clip, const std::vector<cv::Point2d>& points, bool closed,
                   const cv::Scalar& color, double width);
void draw_line(cv::Mat& image, const cv::Rect& clip, const cv::Point2d& a, const cv::Point2d& b,
               const cv::Scalar& color, double width);
void draw_dashed(cv::Mat& image, const cv::Rect& clip, const std::vector<cv::Point2d>& points, const cv::Scalar& color,
                 double width, double dash, double gap);
void draw_disc(cv::Mat& image, const cv::Rect& clip, const cv::Point2d& centre, double radius, const cv::Scalar& color);
void draw_circle(cv::Mat& image, const cv::Rect& clip, const cv::Point2d& centre, double radius,
                 const cv::Scalar& color, double width);
void draw_arrow(cv::Mat& image, const cv::Rect& clip, const cv::Point2d& from, const cv::Point2d& to,
                const cv::Scalar& color, double width, double head_length);
/// Blends a solid rectangle over `rect` with opacity `alpha`.
void blend_rect(cv::Mat& image, const cv::Rect& rect, const cv::Scalar& color, double alpha);

/// Points of a circle (n points, counter-clockwise in the image).
std::vector<cv::Point2d> circle_points(const cv::Point2d& centre, double radius, int n = 24);
/// Convex hull of points (empty input gives empty output).
std::vector<cv::Point2d> convex_hull(const std::vector<cv::Point2d>& points);

/// `text` with every non-printable-ASCII byte replaced by '?' (Hershey fonts have ASCII only).
std::string ascii_only(const std::string& text);

/// A line of text fitted into `max_width` pixels: the scale is reduced down to `min_scale`, then the text is
/// cut and ends in "...".
struct FittedText {
  std::string text;
  double scale = 0.5;
  cv::Size size;  ///< width and height above the baseline
  int baseline = 0;
};
FittedText fit_text(const std::string& text, double max_width, double scale, double min_scale, int thickness = 1);

/// Writes a fitted line with its baseline-left corner at `origin` (clipped to `clip`).
void put_text(cv::Mat& image, const cv::Rect& clip, const FittedText& text, const cv::Point& origin,
              const cv::Scalar& color, int thickness = 1);
/// fit_text + put_text in one go; returns the fitted text.
FittedText put_text(cv::Mat& image, const cv::Rect& clip, const std::string& text, const cv::Point& origin,
                    double scale, const cv::Scalar& color, int thickness = 1, double max_width = 1e9,
                    double min_scale = 0.3);

/// Colour `c` scaled by `intensity` (clamped to 0..255 per channel), as BGR.
cv::Scalar shade(const Color& c, double intensity);
/// Linear mix of two colours, t = 0 → a, 1 → b, as BGR.
cv::Scalar mix(const Color& a, const Color& b, double t);

}  // namespace stap::render::detail
