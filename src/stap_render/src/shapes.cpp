#include "shapes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <utility>

namespace stap::render::detail {

namespace {

constexpr int kCircleSamples = 24;
constexpr Color kWhite{255, 255, 255};

Color scaled(const Color& c, double intensity) {
  auto channel = [intensity](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v * intensity), 0L, 255L));
  };
  return {channel(c.r), channel(c.g), channel(c.b)};
}

cv::Scalar outline_color(const Color& c) { return shade(c, 0.5); }

// A unit vector perpendicular to `axis` pointing as much as possible along `preferred` (or any perpendicular).
Eigen::Vector3d perpendicular_toward(const Eigen::Vector3d& axis, const Eigen::Vector3d& preferred) {
  Eigen::Vector3d p = preferred - preferred.dot(axis) * axis;
  if (p.norm() < 1e-6) p = axis.unitOrthogonal();
  return p.normalized();
}

std::optional<std::vector<cv::Point2d>> project_all(const ViewProjection& projection,
                                                    const std::vector<Eigen::Vector3d>& points) {
  std::vector<cv::Point2d> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    const auto q = projection.project(p);
    if (!q) return std::nullopt;
    out.push_back(q->pixel);
  }
  return out;
}

// Direction (perpendicular to `axis`) of the highlight stripe of a round body at `centre`: between the light and
// the camera, so the stripe is on the visible, lit side.
Eigen::Vector3d highlight_direction(const ViewProjection& projection, const Lighting& lighting,
                                    const Eigen::Vector3d& centre, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d side = perpendicular_toward(axis, projection.toward_camera(centre));
  const Eigen::Vector3d light = perpendicular_toward(axis, lighting.toward_light);
  return perpendicular_toward(axis, light + 1.2 * side);
}

// The highlight stripe of a round body (cylinder, capsule) along `axis` from centre − axis·half_length to
// centre + axis·half_length.
void add_highlight(const ViewProjection& projection, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                   double half_length, double radius, const Eigen::Vector3d& direction, const Color& color,
                   DrawItem* item) {
  const Eigen::Vector3d offset = 0.5 * radius * direction;
  const auto a = projection.project(centre + offset + axis * half_length);
  const auto b = projection.project(centre + offset - axis * half_length);
  if (!a || !b) return;
  const double width = std::max(1.0, 0.35 * radius * projection.pixels_per_metre(centre));
  item->strokes.push_back(
      {Stroke::kPolyline, {a->pixel, b->pixel}, mix(scaled(color, 1.05), kWhite, 0.4), width, false});
}

void add_box(const Shape& shape, const ViewProjection& projection, const Lighting& lighting, DrawItem* item) {
  const Eigen::Matrix3d r = shape.frame.linear();
  const Eigen::Vector3d c = shape.frame.translation();
  const Eigen::Vector3d half = 0.5 * shape.size;
  struct Face {
    double depth;
    std::vector<cv::Point2d> points;
    double intensity;
  };
  std::vector<Face> faces;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    for (const double s : {-1.0, 1.0}) {
      const Eigen::Vector3d normal = s * r.col(k);
      const Eigen::Vector3d centre = c + s * half[k] * r.col(k);
      if (normal.dot(projection.toward_camera(centre)) <= 1e-6) continue;  // faces away (or edge-on)
      const Eigen::Vector3d ui = half[i] * r.col(i), uj = half[j] * r.col(j);
      const auto pts = project_all(projection, {centre + ui + uj, centre - ui + uj, centre - ui - uj, centre + ui - uj});
      const auto mid = projection.project(centre);
      if (!pts || !mid) return;  // partly behind the camera: leave the box out
      faces.push_back({mid->depth, *pts, lighting.intensity(normal)});
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) { return a.depth > b.depth; });
  for (const auto& f : faces) {
    item->strokes.push_back({Stroke::kFill, f.points, shade(shape.color, f.intensity), 1.0, true});
    if (shape.outline) {
      item->strokes.push_back({Stroke::kPolyline, f.points, outline_color(shape.color), 1.0, true});
    }
  }
}

// Piece length of cylinders in perspective views. A long cylinder (the hook's handle) is cut into pieces, each its
// own draw item, so that the painter's sort can put part of it in front of and part behind another object.
constexpr double kCylinderPiece = 0.08;

// The rim points of a cylinder end, from angle 0 in steps of 2π / kCircleSamples, and their outward directions.
void rim(const Eigen::Vector3d& end, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double radius,
         std::vector<Eigen::Vector3d>* points, std::vector<Eigen::Vector3d>* outward) {
  for (int i = 0; i < kCircleSamples; ++i) {
    const double a = 2.0 * M_PI * i / kCircleSamples;
    const Eigen::Vector3d o = std::cos(a) * u + std::sin(a) * v;
    points->push_back(end + radius * o);
    outward->push_back(o);
  }
}

// The arc of a rim whose side surface faces the camera (the visible edge of an end that faces away), as one
// polyline in order.
std::vector<cv::Point2d> visible_arc(const ViewProjection& projection, const std::vector<Eigen::Vector3d>& points,
                                     const std::vector<Eigen::Vector3d>& outward, const std::vector<cv::Point2d>& pixels) {
  const int n = static_cast<int>(points.size());
  std::vector<bool> visible(n);
  for (int i = 0; i < n; ++i) visible[i] = outward[i].dot(projection.toward_camera(points[i])) > 0.0;
  int start = -1;
  for (int i = 0; i < n; ++i) {
    if (visible[i] && !visible[(i + n - 1) % n]) {
      start = i;
      break;
    }
  }
  std::vector<cv::Point2d> arc;
  if (start < 0) return arc;  // all or nothing visible: no edge to draw
  for (int k = 0; k < n && visible[(start + k) % n]; ++k) arc.push_back(pixels[(start + k) % n]);
  return arc;
}

void add_cylinder(const Shape& shape, const ViewProjection& projection, const Lighting& lighting, bool top_view,
                  const DrawItem& prototype, std::vector<DrawItem>* items) {
  const Eigen::Matrix3d r = shape.frame.linear();
  const Eigen::Vector3d c = shape.frame.translation();
  const Eigen::Vector3d axis = r.col(2), u = r.col(0), v = r.col(1);
  const double h = 0.5 * shape.length;
  const Eigen::Vector3d toward = projection.toward_camera(c);
  // One shade and one highlight direction for the whole cylinder, so its pieces match.
  const cv::Scalar body = shade(shape.color, 0.92 * lighting.intensity(perpendicular_toward(axis, toward)));
  const Eigen::Vector3d highlight = highlight_direction(projection, lighting, c, axis);
  const Eigen::Vector3d across = axis.cross(toward).norm() > 1e-9 ? Eigen::Vector3d(axis.cross(toward).normalized())
                                                                   : axis.unitOrthogonal();
  const int pieces = top_view ? 1 : std::max(1, static_cast<int>(std::ceil(shape.length / kCylinderPiece)));
  const double overlap = 0.002;  // inner piece ends overlap a little, so no seam shows between pieces
  for (int k = 0; k < pieces; ++k) {
    const bool first = k == 0, last = k == pieces - 1;
    const double s0 = -h + shape.length * k / pieces - (first ? 0.0 : overlap);
    const double s1 = -h + shape.length * (k + 1) / pieces + (last ? 0.0 : overlap);
    const Eigen::Vector3d e0 = c + s0 * axis, e1 = c + s1 * axis, mid = 0.5 * (e0 + e1);
    std::vector<Eigen::Vector3d> rim0, out0, rim1, out1;
    rim(e0, u, v, shape.radius, &rim0, &out0);
    rim(e1, u, v, shape.radius, &rim1, &out1);
    const auto p0 = project_all(projection, rim0);
    const auto p1 = project_all(projection, rim1);
    const auto m = projection.project(mid);
    if (!p0 || !p1 || !m) return;
    DrawItem item = prototype;
    item.depth = m->depth;
    std::vector<cv::Point2d> all = *p0;
    all.insert(all.end(), p1->begin(), p1->end());
    item.strokes.push_back({Stroke::kFill, convex_hull(all), body, 1.0, true});
    // The stripe stops short of the true ends. Between pieces it runs on by a radius: a nearer piece's fill
    // reaches that far over its neighbour (the rim ellipse), and would otherwise cut gaps into the stripe.
    const double h0 = std::max(s0 - shape.radius, -0.92 * h), h1 = std::min(s1 + shape.radius, 0.92 * h);
    if (h1 > h0) {
      add_highlight(projection, c + 0.5 * (h0 + h1) * axis, axis, 0.5 * (h1 - h0), shape.radius, highlight,
                    shape.color, &item);
    }
    if (shape.outline) {
      // The two silhouette lines along the sides.
      for (const double side : {-1.0, 1.0}) {
        const auto a = projection.project(e0 + side * shape.radius * across);
        const auto b = projection.project(e1 + side * shape.radius * across);
        if (a && b) item.strokes.push_back({Stroke::kPolyline, {a->pixel, b->pixel}, outline_color(shape.color), 1.0, false});
      }
    }
    // The true ends: a cap facing the camera is filled and outlined; one facing away shows its visible rim edge.
    for (const int e : {0, 1}) {
      if ((e == 0 && !first) || (e == 1 && !last)) continue;
      const Eigen::Vector3d normal = (e == 0 ? -1.0 : 1.0) * axis;
      const Eigen::Vector3d& end = e == 0 ? e0 : e1;
      const auto& pixels = e == 0 ? *p0 : *p1;
      if (normal.dot(projection.toward_camera(end)) > 0.02) {
        item.strokes.push_back({Stroke::kFill, pixels, shade(shape.color, lighting.intensity(normal)), 1.0, true});
        if (shape.outline) item.strokes.push_back({Stroke::kPolyline, pixels, outline_color(shape.color), 1.0, true});
      } else if (shape.outline) {
        const auto arc = visible_arc(projection, e == 0 ? rim0 : rim1, e == 0 ? out0 : out1, pixels);
        if (arc.size() >= 2) item.strokes.push_back({Stroke::kPolyline, arc, outline_color(shape.color), 1.0, false});
      }
    }
    items->push_back(std::move(item));
  }
}

void add_capsule(const Shape& shape, const ViewProjection& projection, const Lighting& lighting, DrawItem* item) {
  const Eigen::Vector3d c = shape.frame.translation();
  const Eigen::Vector3d axis = shape.frame.linear().col(2);
  const double h = 0.5 * shape.length;
  std::vector<cv::Point2d> all;
  for (const double s : {-1.0, 1.0}) {
    const Eigen::Vector3d end = c + s * h * axis;
    const auto p = projection.project(end);
    if (!p) return;
    const auto circle = circle_points(p->pixel, shape.radius * projection.pixels_per_metre(end), kCircleSamples);
    all.insert(all.end(), circle.begin(), circle.end());
  }
  const std::vector<cv::Point2d> hull = convex_hull(all);
  const Eigen::Vector3d side = perpendicular_toward(axis, projection.toward_camera(c));
  item->strokes.push_back({Stroke::kFill, hull, shade(shape.color, 0.92 * lighting.intensity(side)), 1.0, true});
  if (shape.outline) item->strokes.push_back({Stroke::kPolyline, hull, outline_color(shape.color), 1.0, true});
  add_highlight(projection, c, axis, h, shape.radius, highlight_direction(projection, lighting, c, axis), shape.color,
                item);
}

void add_sphere(const Shape& shape, const ViewProjection& projection, const Lighting& lighting, DrawItem* item) {
  const Eigen::Vector3d c = shape.frame.translation();
  const auto p = projection.project(c);
  if (!p) return;
  const double radius = shape.radius * projection.pixels_per_metre(c);
  const Eigen::Vector3d toward = projection.toward_camera(c);
  const auto disc = circle_points(p->pixel, radius, kCircleSamples);
  item->strokes.push_back({Stroke::kFill, disc, shade(shape.color, 0.92 * lighting.intensity(toward)), 1.0, true});
  if (shape.outline) item->strokes.push_back({Stroke::kPolyline, disc, outline_color(shape.color), 1.0, true});
  const Eigen::Vector3d spot = perpendicular_toward(toward, lighting.toward_light);
  const auto q = projection.project(c + 0.4 * shape.radius * spot);
  if (q) {
    item->strokes.push_back({Stroke::kFill, circle_points(q->pixel, 0.35 * radius, 16),
                             mix(scaled(shape.color, 1.05), kWhite, 0.4), 1.0, true});
  }
}

}  // namespace

double Lighting::intensity(const Eigen::Vector3d& normal) const {
  return ambient + (1.0 - ambient) * std::max(0.0, normal.dot(toward_light));
}

void add_shape(const Shape& shape, const ViewProjection& projection, bool top_view, const Lighting& lighting,
               std::vector<DrawItem>* items) {
  if (!shape.frame.matrix().allFinite()) return;
  const auto centre = projection.project(shape.frame.translation());
  if (!centre) return;
  DrawItem item;
  item.layer = shape.layer;
  item.depth = centre->depth;
  item.alpha = top_view ? shape.alpha_top : shape.alpha_oblique;
  item.owner = shape.owner;
  item.group = shape.group;
  switch (shape.type) {
    case Shape::kBox:
      add_box(shape, projection, lighting, &item);
      break;
    case Shape::kCylinder:
      add_cylinder(shape, projection, lighting, top_view, item, items);
      return;
    case Shape::kCapsule:
      add_capsule(shape, projection, lighting, &item);
      break;
    case Shape::kSphere:
      add_sphere(shape, projection, lighting, &item);
      break;
  }
  if (!item.strokes.empty()) items->push_back(std::move(item));
}

}  // namespace stap::render::detail
