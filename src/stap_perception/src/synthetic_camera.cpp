// The synthetic camera's drawing: primitives → painter's order → ideal pinhole canvas → lens distortion.
#include "stap_perception/synthetic_camera.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "stap_motion/panda_model.hpp"
#include "stap_motion/scene_geometry.hpp"
#include "stap_perception/tag_detector.hpp"
#include "stap_perception/tag_layout.hpp"

namespace stap::perception {

namespace {

constexpr int kArmLabel = 200;
constexpr int kFirstPlateLabel = 201;
constexpr int kShift = 4;  // sub-pixel bits of fillConvexPoly
constexpr double kNear = 0.02;

struct Part {
  motion::LinkGeometry geometry;  // offset = world pose of the shape
  cv::Vec3b rgb;
  int label = 0;
  int plate = -1;                 // index into the tag plates, for plates
};

struct Group {
  int layer = 2;
  double depth = 0.0;
  double bottom = 1e300, top = -1e300;  // the z range of its shapes (tag plates aside)
  std::vector<Part> parts;
};

// Lowest and highest z of a shape in its world pose (offset).
std::pair<double, double> z_range(const motion::LinkGeometry& g) {
  const Eigen::Matrix3d& r = g.offset.linear();
  double half = g.radius;
  if (g.shape == motion::LinkGeometry::kBox) {
    half = 0.5 * (std::abs(r(2, 0)) * g.box_size.x() + std::abs(r(2, 1)) * g.box_size.y() + std::abs(r(2, 2)) * g.box_size.z());
  } else if (g.shape == motion::LinkGeometry::kCapsule) {
    half += 0.5 * g.length * std::abs(r(2, 2));
  }
  const double z = g.offset.translation().z();
  return {z - half, z + half};
}

// Slack of "wholly below": resting objects sink into their supports (the simulator's contacts allow 1 mm).
constexpr double kBelowSlack = 0.005;

// Painter's order within a layer: far to near, except that a group wholly below another one's bottom (a rack under
// the box on it) is drawn first. Seen from above that plane it cannot hide anything above it, while the distance
// of the frames alone puts a box at the rack's far edge behind the rack's top. Greedy: the farthest group whose
// groups below are all drawn.
void order_supports_first(std::vector<Group>& groups, const Eigen::Vector3d& eye) {
  std::vector<Group> out;
  std::vector<bool> done(groups.size(), false);
  auto below = [&](const Group& b, const Group& a) {
    return b.layer == a.layer && b.top <= a.bottom + kBelowSlack && eye.z() > b.top && b.top < a.top;
  };
  for (std::size_t n = 0; n < groups.size(); ++n) {
    std::size_t pick = groups.size();
    for (std::size_t i = 0; i < groups.size() && pick == groups.size(); ++i) {
      if (done[i]) continue;
      bool ready = true;
      for (std::size_t j = 0; j < groups.size() && ready; ++j) ready = done[j] || j == i || !below(groups[j], groups[i]);
      if (ready) pick = i;
    }
    if (pick == groups.size()) {  // no order satisfies every constraint (not for resting objects): far to near
      for (std::size_t i = 0; i < groups.size() && pick == groups.size(); ++i) {
        if (!done[i]) pick = i;
      }
    }
    done[pick] = true;
    out.push_back(std::move(groups[pick]));
  }
  groups = std::move(out);
}

struct Plate {
  KnownTag tag;
  double edge = 0.0;       // plate edge [m]
  cv::Mat texture;         // grey, white margin around the bitmap
  std::string object;
};

}  // namespace

struct SyntheticCamera::Impl {
  CameraInfo info;
  PinholeCamera camera;
  PerceptionConfig layout;
  Appearance look;
  std::vector<KnownTag> known;
  std::vector<Plate> plates;
  motion::PandaModel panda;
  Eigen::Isometry3d camera_from_world;
  // Ideal (undistorted) canvas: the image plus a margin so that distortion never samples outside it.
  cv::Size canvas;
  double pad_x = 0, pad_y = 0;
  cv::Mat map_x, map_y;  // distorted pixel → canvas pixel (empty without distortion)

  Impl(CameraInfo i, PerceptionConfig l, Appearance a)
      : info(std::move(i)), camera(info), layout(std::move(l)), look(std::move(a)), known(known_tags(layout)) {
    camera_from_world = info.parent_from_camera.inverse();
    const TagFamily family(layout.apriltag.family);
    const int cells = family.bitmap(0).cols + 2 * look.tag_margin_cells;
    for (const KnownTag& t : known) {
      Plate p;
      p.tag = t;
      p.object = t.object;
      p.edge = t.size * cells / family.width_at_border();
      cv::Mat bitmap = family.bitmap(t.id);
      cv::Mat padded;
      cv::copyMakeBorder(bitmap, padded, look.tag_margin_cells, look.tag_margin_cells, look.tag_margin_cells,
                         look.tag_margin_cells, cv::BORDER_CONSTANT, cv::Scalar(255));
      cv::resize(padded, p.texture, cv::Size(), 16, 16, cv::INTER_NEAREST);
      plates.push_back(p);
    }
    canvas = cv::Size(info.width, info.height);
    if (camera.distorted()) {
      std::vector<cv::Point2f> pixels, ideal;
      for (int v = 0; v < info.height; ++v) {
        for (int u = 0; u < info.width; ++u) pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
      }
      const cv::Matx33d k(info.fx, 0, info.cx, 0, info.fy, info.cy, 0, 0, 1);
      const std::vector<double> d(info.distortion.begin(), info.distortion.end());
      cv::undistortPoints(pixels, ideal, k, d, cv::noArray(), k);
      float x0 = 0, y0 = 0, x1 = info.width - 1.f, y1 = info.height - 1.f;
      for (const auto& p : ideal) {
        x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
      }
      pad_x = std::ceil(-x0) + 2;
      pad_y = std::ceil(-y0) + 2;
      canvas = cv::Size(static_cast<int>(std::ceil(x1 + pad_x)) + 3, static_cast<int>(std::ceil(y1 + pad_y)) + 3);
      map_x.create(info.height, info.width, CV_32FC1);
      map_y.create(info.height, info.width, CV_32FC1);
      for (int i = 0; i < static_cast<int>(ideal.size()); ++i) {
        map_x.at<float>(i / info.width, i % info.width) = ideal[i].x + static_cast<float>(pad_x);
        map_y.at<float>(i / info.width, i % info.width) = ideal[i].y + static_cast<float>(pad_y);
      }
    }
  }

  // Ideal canvas pixel of a camera-frame point in front of the near plane.
  cv::Point2d to_canvas(const Eigen::Vector3d& c) const {
    return {info.fx * c.x() / c.z() + info.cx + pad_x, info.fy * c.y() / c.z() + info.cy + pad_y};
  }

  double shade(const Eigen::Vector3d& normal_world) const {
    return look.ambient + (1.0 - look.ambient) * std::max(0.0, normal_world.dot(look.light.normalized()));
  }

  static cv::Scalar bgr(const cv::Vec3b& rgb, double s) {
    return cv::Scalar(std::min(255.0, rgb[2] * s), std::min(255.0, rgb[1] * s), std::min(255.0, rgb[0] * s));
  }

  // Clips a world polygon to the near plane and returns its canvas vertices (sub-pixel fixed point).
  std::vector<cv::Point> polygon(const std::vector<Eigen::Vector3d>& world) const {
    std::vector<Eigen::Vector3d> in, out;
    for (const auto& w : world) in.push_back(camera_from_world * w);
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Eigen::Vector3d& a = in[i];
      const Eigen::Vector3d& b = in[(i + 1) % in.size()];
      if (a.z() >= kNear) out.push_back(a);
      if ((a.z() >= kNear) != (b.z() >= kNear)) out.push_back(a + (b - a) * ((kNear - a.z()) / (b.z() - a.z())));
    }
    std::vector<cv::Point> p;
    for (const auto& c : out) {
      const cv::Point2d q = to_canvas(c);
      p.emplace_back(static_cast<int>(std::lround(q.x * (1 << kShift))), static_cast<int>(std::lround(q.y * (1 << kShift))));
    }
    return p;
  }

  void fill(cv::Mat* image, cv::Mat* labels, const std::vector<cv::Point>& p, const cv::Scalar& color, int label) const {
    if (p.size() < 3) return;
    if (image) cv::fillConvexPoly(*image, p, color, cv::LINE_AA, kShift);
    if (labels) cv::fillConvexPoly(*labels, p, cv::Scalar(label), cv::LINE_8, kShift);
  }

  void draw_box(const Part& part, cv::Mat* image, cv::Mat* labels) const {
    const Eigen::Isometry3d& pose = part.geometry.offset;
    const Eigen::Vector3d h = 0.5 * part.geometry.box_size;
    const Eigen::Vector3d eye = info.parent_from_camera.translation();
    for (int axis = 0; axis < 3; ++axis) {
      for (int sign : {-1, 1}) {
        const Eigen::Vector3d n = sign * pose.linear().col(axis);
        const Eigen::Vector3d centre = pose * (sign * h[axis] * Eigen::Vector3d::Unit(axis));
        if (n.dot(eye - centre) <= 0) continue;  // back face
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        std::vector<Eigen::Vector3d> corners;
        for (auto [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
          Eigen::Vector3d local = Eigen::Vector3d::Zero();
          local[axis] = sign * h[axis];
          local[u] = a * h[u];
          local[v] = b * h[v];
          corners.push_back(pose * local);
        }
        fill(image, labels, polygon(corners), bgr(part.rgb, shade(n)), part.label);
      }
    }
  }

  // Capsules and spheres: the convex hull of points on their end spheres, flat shaded.
  void draw_round(const Part& part, cv::Mat* image, cv::Mat* labels) const {
    const auto& g = part.geometry;
    const double half = g.shape == motion::LinkGeometry::kCapsule ? 0.5 * g.length : 0.0;
    std::vector<cv::Point> points;
    const int n = 48;
    for (double end : {-half, half}) {
      const Eigen::Vector3d centre = g.offset * Eigen::Vector3d(0, 0, end);
      for (int i = 0; i < n; ++i) {  // a Fibonacci sphere
        const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = i * 2.399963;
        const Eigen::Vector3d c = camera_from_world * (centre + g.radius * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z));
        if (c.z() < kNear) return;
        const cv::Point2d q = to_canvas(c);
        points.emplace_back(static_cast<int>(std::lround(q.x * (1 << kShift))), static_cast<int>(std::lround(q.y * (1 << kShift))));
      }
    }
    std::vector<cv::Point> hull;
    cv::convexHull(points, hull);
    fill(image, labels, hull, bgr(part.rgb, 0.5 * (1 + look.ambient)), part.label);
  }

  std::array<Eigen::Vector3d, 4> plate_corners(const Plate& p, const Eigen::Isometry3d& world_from_object) const {
    // Bitmap top-left, top-right, bottom-right, bottom-left (the texture's corners in reading order).
    const Eigen::Vector3d right(std::cos(p.tag.yaw), std::sin(p.tag.yaw), 0), up(-std::sin(p.tag.yaw), std::cos(p.tag.yaw), 0);
    const double h = 0.5 * p.edge;
    const Eigen::Vector3d c = p.tag.center;
    return {world_from_object * (c - h * right + h * up), world_from_object * (c + h * right + h * up),
            world_from_object * (c + h * right - h * up), world_from_object * (c - h * right - h * up)};
  }

  void draw_plate(const Part& part, const Eigen::Isometry3d& world_from_object, cv::Mat* image, cv::Mat* labels) const {
    const Plate& plate = plates[part.plate];
    const auto corners = plate_corners(plate, world_from_object);
    const Eigen::Vector3d normal = world_from_object.linear() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d eye = info.parent_from_camera.translation();
    if (normal.dot(eye - corners[0]) <= 0) return;
    std::vector<cv::Point2f> dst;
    for (const auto& w : corners) {
      const Eigen::Vector3d c = camera_from_world * w;
      if (c.z() < kNear) return;
      const cv::Point2d q = to_canvas(c);
      dst.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
    }
    if (labels) {
      std::vector<Eigen::Vector3d> w(corners.begin(), corners.end());
      fill(nullptr, labels, polygon(w), cv::Scalar(), part.label);
    }
    if (!image) return;
    const float n = static_cast<float>(plate.texture.cols);
    const std::vector<cv::Point2f> src{{-0.5f, -0.5f}, {n - 0.5f, -0.5f}, {n - 0.5f, n - 0.5f}, {-0.5f, n - 0.5f}};
    const cv::Rect roi = cv::boundingRect(dst) & cv::Rect(0, 0, image->cols, image->rows);
    if (roi.area() == 0) return;
    cv::Mat h = cv::getPerspectiveTransform(src, dst);
    const cv::Matx33d shift(1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1);
    h = cv::Mat(shift) * h;
    cv::Mat texture;
    cv::cvtColor(plate.texture, texture, cv::COLOR_GRAY2BGR);
    texture.convertTo(texture, -1, shade(normal), 0);
    cv::Mat target = (*image)(roi);
    cv::warpPerspective(texture, target, h, roi.size(), cv::INTER_AREA, cv::BORDER_TRANSPARENT);
  }

  cv::Vec3b color_of(const SceneObject& o) const {
    switch (o.kind) {
      case ObjectKind::kTable: return look.table_rgb;
      case ObjectKind::kHook: return look.hook_rgb;
      case ObjectKind::kRack: return look.rack_rgb;
      case ObjectKind::kBox: {
        const auto it = look.box_rgb.find(o.name);
        return it == look.box_rgb.end() ? look.other_box_rgb : it->second;
      }
    }
    return look.other_box_rgb;
  }

  std::vector<Group> groups(const WorldSnapshot& snapshot, std::vector<Eigen::Isometry3d>& plate_hosts) const {
    const Eigen::Vector3d eye = info.parent_from_camera.translation();
    std::vector<Group> out;
    plate_hosts.assign(plates.size(), Eigen::Isometry3d::Identity());
    Group table_tags;
    table_tags.layer = 1;
    for (std::size_t i = 0; i < snapshot.objects.size(); ++i) {
      const SceneObject& o = snapshot.objects[i];
      if (!o.state.pose.position.allFinite()) continue;
      Group g;
      g.layer = o.kind == ObjectKind::kTable ? 0 : 2;
      g.depth = (o.state.pose.position - eye).norm();
      const Eigen::Isometry3d pose = o.state.pose.isometry();
      for (motion::LinkGeometry part : motion::object_geometry(o)) {
        part.offset = pose * part.offset;
        g.parts.push_back({part, color_of(o), o.kind == ObjectKind::kTable ? 1 : static_cast<int>(i) + 2, -1});
      }
      std::sort(g.parts.begin(), g.parts.end(), [&](const Part& a, const Part& b) {
        return (a.geometry.offset.translation() - eye).norm() > (b.geometry.offset.translation() - eye).norm();
      });
      for (std::size_t k = 0; k < plates.size(); ++k) {
        if (plates[k].object != o.name || o.kind == ObjectKind::kTable) continue;  // table tags: world frame
        plate_hosts[k] = pose;
        g.parts.push_back({{}, {}, kFirstPlateLabel + static_cast<int>(k), static_cast<int>(k)});
      }
      out.push_back(std::move(g));
    }
    for (std::size_t k = 0; k < plates.size(); ++k) {
      if (plates[k].object == "table") table_tags.parts.push_back({{}, {}, kFirstPlateLabel + static_cast<int>(k), static_cast<int>(k)});
    }
    out.push_back(std::move(table_tags));
    const auto links = panda.link_poses(Eigen::Map<const motion::JointVector>(snapshot.arm_joints.data()));
    for (motion::LinkGeometry part : panda.collision_geometry()) {
      if (part.link != motion::LinkGeometry::kWorld) part.offset = links[part.link] * part.offset;
      Group g;
      g.depth = (part.offset.translation() - eye).norm();
      const bool gripper = part.name.find("hand") != std::string::npos || part.name.find("finger") != std::string::npos;
      g.parts.push_back({part, gripper ? look.gripper_rgb : look.arm_rgb, kArmLabel, -1});
      out.push_back(std::move(g));
    }
    for (Group& g : out) {
      for (const Part& p : g.parts) {
        if (p.plate >= 0) continue;
        const auto [bottom, top] = z_range(p.geometry);
        g.bottom = std::min(g.bottom, bottom);
        g.top = std::max(g.top, top);
      }
    }
    std::stable_sort(out.begin(), out.end(), [](const Group& a, const Group& b) {
      return a.layer != b.layer ? a.layer < b.layer : a.depth > b.depth;
    });
    order_supports_first(out, eye);
    return out;
  }

  void draw_part(const Part& part, const std::vector<Eigen::Isometry3d>& hosts, cv::Mat* image, cv::Mat* labels) const {
    if (part.plate >= 0) {
      draw_plate(part, hosts[part.plate], image, labels);
    } else if (part.geometry.shape == motion::LinkGeometry::kBox) {
      draw_box(part, image, labels);
    } else {
      draw_round(part, image, labels);
    }
  }

  cv::Mat distort(const cv::Mat& canvas_image, int interpolation) const {
    if (map_x.empty()) return canvas_image;
    cv::Mat out;
    cv::remap(canvas_image, out, map_x, map_y, interpolation, cv::BORDER_REPLICATE);
    return out;
  }
};

SyntheticCamera::SyntheticCamera(CameraInfo camera, PerceptionConfig layout, Appearance appearance)
    : impl_(std::make_unique<Impl>(std::move(camera), std::move(layout), std::move(appearance))) {}
SyntheticCamera::~SyntheticCamera() = default;
SyntheticCamera::SyntheticCamera(SyntheticCamera&&) noexcept = default;
SyntheticCamera& SyntheticCamera::operator=(SyntheticCamera&&) noexcept = default;
const CameraInfo& SyntheticCamera::camera() const { return impl_->info; }

void SyntheticCamera::draw(const WorldSnapshot& snapshot, SyntheticView& view) const {
  const Impl& m = *impl_;
  std::vector<Eigen::Isometry3d> hosts;
  const std::vector<Group> groups = m.groups(snapshot, hosts);
  const Appearance& look = m.look;
  cv::Mat image(m.canvas, CV_8UC3, cv::Scalar(look.floor_rgb[2], look.floor_rgb[1], look.floor_rgb[0]));
  cv::Mat labels(m.canvas, CV_8UC1, cv::Scalar(0));
  for (const Group& g : groups) {
    for (const Part& p : g.parts) m.draw_part(p, hosts, &image, &labels);
  }
  view.objects.clear();
  for (std::size_t i = 0; i < snapshot.objects.size(); ++i) {
    const SceneObject& o = snapshot.objects[i];
    ObjectTruth t;
    t.name = o.name;
    t.label = o.kind == ObjectKind::kTable ? 1 : static_cast<int>(i) + 2;
    t.visible_pixels = cv::countNonZero(labels == t.label);
    cv::Mat alone(m.canvas, CV_8UC1, cv::Scalar(0));
    for (const Group& g : groups) {
      for (const Part& p : g.parts) {
        if (p.label == t.label) m.draw_part(p, hosts, nullptr, &alone);
      }
    }
    t.full_pixels = cv::countNonZero(alone);
    view.objects.push_back(t);
  }
  view.tags.clear();
  for (std::size_t k = 0; k < m.plates.size(); ++k) {
    const Plate& plate = m.plates[k];
    TagTruth t;
    t.id = plate.tag.id;
    t.object = plate.object;
    const SceneObject* host = plate.object == "table" ? nullptr : snapshot.find_object(plate.object);
    if (plate.object != "table" && !host) continue;  // the object is not in this scene
    const Eigen::Isometry3d world_from_object = host ? host->state.pose.isometry() : Eigen::Isometry3d::Identity();
    std::vector<Eigen::Vector3d> square;
    std::vector<Eigen::Vector2d> pixels;
    t.inside_image = true;
    for (const auto& c : plate.tag.corners) {
      square.push_back(world_from_object * c);
      const auto p = m.camera.project(m.camera_from_world * square.back());
      if (!p) {
        t.inside_image = false;
        break;
      }
      pixels.push_back(*p);
      t.inside_image = t.inside_image && p->x() >= 0 && p->y() >= 0 && p->x() <= m.info.width - 1 && p->y() <= m.info.height - 1;
    }
    if (pixels.size() == 4) {
      t.min_edge_px = 1e300;
      for (int i = 0; i < 4; ++i) t.min_edge_px = std::min(t.min_edge_px, (pixels[i] - pixels[(i + 1) % 4]).norm());
      // Over the whole plate: a tag whose white margin is covered is as good as hidden to a detector.
      const auto plate_world = m.plate_corners(plate, world_from_object);
      cv::Mat mask(m.canvas, CV_8UC1, cv::Scalar(0));
      m.fill(nullptr, &mask, m.polygon(std::vector<Eigen::Vector3d>(plate_world.begin(), plate_world.end())), cv::Scalar(), 255);
      const int total = cv::countNonZero(mask);
      const int seen = cv::countNonZero(mask & (labels == kFirstPlateLabel + static_cast<int>(k)));
      t.visible_fraction = total > 0 ? static_cast<double>(seen) / total : 0.0;
    } else {
      t.min_edge_px = 0.0;
    }
    view.tags.push_back(t);
  }
  view.image = m.distort(image, cv::INTER_LINEAR);
  view.labels = m.distort(labels, cv::INTER_NEAREST);
}

SyntheticView SyntheticCamera::render(const WorldSnapshot& snapshot, const NoiseModel& noise, std::uint64_t seed) const {
  SyntheticView view;
  draw(snapshot, view);
  view.exposure_gain = apply_image_noise(view.image, noise, seed);
  view.believed_camera = miscalibrate(impl_->info, noise, seed);
  return view;
}

}  // namespace stap::perception
