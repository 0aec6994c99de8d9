// render_scene: builds the world's solids once, then draws them through the top and the oblique projection.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "canvas.hpp"
#include "shapes.hpp"
#include "stap_core/errors.hpp"
#include "stap_motion/panda_model.hpp"
#include "stap_render/projection.hpp"
#include "stap_render/render.hpp"

namespace stap::render {

namespace {

using detail::DrawItem;
using detail::Shape;
using detail::Stroke;

// ------------------------------------------------------------------------------------------ reference geometry

// Table (reference §1.2): 1.2 × 0.9 × 0.05, top at z = 0, centred at x = 0.3.
const Eigen::Vector3d kTableSize(1.2, 0.9, 0.05);
const Eigen::Vector3d kTableCentre(0.3, 0.0, -0.025);
// Workspace constants (reference §1.2).
constexpr double kWorkspaceXMin = 0.40;
constexpr double kWorkspaceRadius = 0.70;
constexpr double kOperationalXMin = 0.50;
constexpr double kOperationalXMax = 0.60;
constexpr double kObstructionXMin = 0.575;
constexpr double kObstructionXMax = 0.70;
// Hook (reference §1.3).
constexpr double kHookRadius = 0.02;
constexpr double kHookHeadLength = 0.2;
constexpr double kHookHandleLength = 0.38;
// Rack (reference §1.3).
const Eigen::Vector3d kRackSize(0.22, 0.32, 0.16);
constexpr double kRackThickness = 0.01;

constexpr Color kBaseColor{176, 178, 184};
constexpr Color kPadColor{50, 50, 56};
constexpr Color kGridColor{90, 70, 40};
constexpr Color kWorkspaceColor{0, 125, 60};
constexpr Color kOperationalColor{60, 140, 230};
constexpr Color kObstructionColor{235, 120, 20};
constexpr Color kAxisX{210, 30, 30};
constexpr Color kAxisY{20, 160, 40};
constexpr Color kAxisZ{30, 70, 220};
constexpr Color kMutedText{95, 95, 95};

constexpr double kArmAlphaTop = 0.6;
constexpr double kGhostAlpha = 0.3;

bool finite_pose(const Pose& pose) {
  return pose.position.allFinite() && pose.orientation.coeffs().allFinite() && pose.orientation.norm() > 1e-9;
}

Eigen::Isometry3d isometry_of(const Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = pose.orientation.normalized().toRotationMatrix();
  t.translation() = pose.position;
  return t;
}

Eigen::Isometry3d translated(const Eigen::Isometry3d& frame, const Eigen::Vector3d& offset) {
  return frame * Eigen::Translation3d(offset);
}

// A frame whose local z runs along `axis` (0 = x, 1 = y) of `frame`, at `offset` in `frame`.
Eigen::Isometry3d axis_frame(const Eigen::Isometry3d& frame, const Eigen::Vector3d& offset, int axis) {
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  local.translation() = offset;
  if (axis == 0) local.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  if (axis == 1) local.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return frame * local;
}

bool positive(const Eigen::Vector3d& v) { return v.allFinite() && (v.array() > 0.0).all(); }

std::string format(const char* fmt, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), fmt, a);
  return buffer;
}

// ------------------------------------------------------------------------------------------------ the scene

struct Label {
  int owner = -1;
  std::string text;
  Color color;
  Eigen::Vector3d anchor;  ///< a point on the object the label's leader line points at
};

struct Scene {
  std::vector<Shape> shapes;
  std::vector<Label> labels;
  Eigen::Vector3d table_centre = kTableCentre;
  Eigen::Vector3d table_size = kTableSize;
  std::vector<std::string> notes;  // what could not be drawn, mismatches
  std::optional<motion::JointVector> arm;
};

Shape make_box(const Eigen::Isometry3d& frame, const Eigen::Vector3d& size, const Color& color, int owner) {
  Shape s;
  s.type = Shape::kBox;
  s.frame = frame;
  s.size = size;
  s.color = color;
  s.owner = owner;
  return s;
}

void add_hook(const SceneObject& object, int owner, Scene* scene) {
  const Eigen::Isometry3d frame = isometry_of(object.state.pose);
  const double head = object.state.head_length > 0.0 ? object.state.head_length : kHookHeadLength;
  const double handle = object.state.handle_length > 0.0 ? object.state.handle_length : kHookHandleLength;
  // handle_y's sign says which side of the head the handle leaves from; the reference uses −1.
  const double side = object.state.handle_y > 0.0 ? 1.0 : -1.0;
  const double r = kHookRadius;
  // The object frame is the bounding-box centre; the joint of handle and head sits at one corner of it.
  const Eigen::Vector3d joint(0.5 * (handle - r), side * 0.5 * (head - r), 0.0);
  const Color color = object_color(object.name, object.kind);
  Shape handle_shape;
  handle_shape.type = Shape::kCylinder;
  handle_shape.frame = axis_frame(frame, joint - Eigen::Vector3d(0.5 * handle, 0, 0), 0);
  handle_shape.radius = r;
  handle_shape.length = handle;
  handle_shape.color = color;
  handle_shape.owner = owner;
  Shape head_shape = handle_shape;
  head_shape.frame = axis_frame(frame, joint - Eigen::Vector3d(0, side * 0.5 * head, 0), 1);
  head_shape.length = head;
  Shape joint_shape = handle_shape;
  joint_shape.type = Shape::kSphere;
  joint_shape.frame = translated(frame, joint);
  joint_shape.length = 0.0;
  scene->shapes.push_back(handle_shape);
  scene->shapes.push_back(head_shape);
  scene->shapes.push_back(joint_shape);
}

void add_rack(const SceneObject& object, int owner, Scene* scene) {
  const Eigen::Isometry3d frame = isometry_of(object.state.pose);
  const Eigen::Vector3d size = positive(object.state.box_size) ? object.state.box_size : kRackSize;
  const double t = kRackThickness;
  const Color color = object_color(object.name, object.kind);
  // The object origin is the centre of the top face; everything hangs below it.
  scene->shapes.push_back(
      make_box(translated(frame, {0, 0, -0.5 * t}), {size.x(), size.y(), t}, color, owner));
  const double leg_height = size.z() - 2.0 * t;
  const double lx = 0.5 * (size.x() - t), ly = 0.5 * (size.y() - t);
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      scene->shapes.push_back(make_box(translated(frame, {sx * lx, sy * ly, -0.5 * size.z()}),
                                       {t, t, leg_height}, color, owner));
    }
  }
  for (const double sy : {-1.0, 1.0}) {
    scene->shapes.push_back(
        make_box(translated(frame, {0, sy * ly, -size.z() + 0.5 * t}), {size.x(), t, t}, color, owner));
  }
}

const motion::PandaModel& panda() {
  static const motion::PandaModel model;
  return model;
}

std::optional<motion::JointVector> joints_of(const std::array<double, 7>& q) {
  motion::JointVector joints;
  for (int i = 0; i < 7; ++i) {
    if (!std::isfinite(q[i])) return std::nullopt;
    joints[i] = q[i];
  }
  return joints;
}

// The arm's links, hand and pads at `joints` (base excluded).
void add_arm(const motion::JointVector& joints, double opening, bool ghost, int group, Scene* scene) {
  const motion::PandaModel& model = panda();
  const auto frames = model.link_poses(joints);
  for (const auto& g : model.collision_geometry()) {
    if (g.link == motion::LinkGeometry::kWorld) continue;
    Shape s;
    s.frame = frames[g.link] * g.offset;
    s.owner = -1;
    if (g.shape == motion::LinkGeometry::kCapsule) {
      s.type = Shape::kCapsule;
      s.radius = g.radius;
      s.length = g.length;
    } else if (g.shape == motion::LinkGeometry::kSphere) {
      s.type = Shape::kSphere;
      s.radius = g.radius;
    } else {
      s.type = Shape::kBox;
      s.size = g.box_size;
    }
    s.color = g.link == motion::kHandFrame ? colors::kGripper : colors::kArm;
    s.alpha_top = kArmAlphaTop;
    s.group = group;
    if (ghost) {
      s.color = colors::kGhostArm;
      s.layer = 2;
      s.alpha_top = s.alpha_oblique = kGhostAlpha;
      s.outline = false;
    }
    scene->shapes.push_back(s);
  }
  const Eigen::Isometry3d ee = model.end_effector_pose(joints);
  for (const auto& pad : model.gripper().pad_poses_in_end_effector(opening)) {
    Shape s = make_box(ee * pad, model.gripper().pad_size, ghost ? colors::kGhostArm : kPadColor, -1);
    s.alpha_top = ghost ? kGhostAlpha : kArmAlphaTop;
    s.group = group;
    if (ghost) {
      s.layer = 2;
      s.alpha_oblique = kGhostAlpha;
      s.outline = false;
    }
    scene->shapes.push_back(s);
  }
}

Scene build_scene(const WorldSnapshot& snapshot, const RenderOptions& options) {
  Scene scene;
  bool have_table = false;
  for (int i = 0; i < static_cast<int>(snapshot.objects.size()); ++i) {
    const SceneObject& object = snapshot.objects[i];
    if (!finite_pose(object.state.pose)) {
      scene.notes.push_back("not drawn: " + object.name + " (non-finite pose)");
      continue;
    }
    const Color color = object_color(object.name, object.kind);
    switch (object.kind) {
      case ObjectKind::kTable: {
        const Eigen::Vector3d size = positive(object.state.box_size) ? object.state.box_size : kTableSize;
        Shape table = make_box(isometry_of(object.state.pose), size, color, -1);
        table.layer = 0;
        table.outline = true;
        scene.shapes.push_back(table);
        if (!have_table) {
          scene.table_centre = object.state.pose.position;
          scene.table_size = size;
        }
        have_table = true;
        continue;  // no label: the table is obvious
      }
      case ObjectKind::kBox: {
        Eigen::Vector3d size = object.state.box_size;
        if (!positive(size)) {
          size = Eigen::Vector3d::Constant(0.05);
          scene.notes.push_back(object.name + ": no box size, drawn as a 5 cm cube");
        }
        scene.shapes.push_back(make_box(isometry_of(object.state.pose), size, color, i));
        break;
      }
      case ObjectKind::kHook:
        add_hook(object, i, &scene);
        break;
      case ObjectKind::kRack:
        add_rack(object, i, &scene);
        break;
    }
    std::string text = object.name;
    if (!snapshot.held_object.empty() && object.name == snapshot.held_object) text += " (held)";
    const Eigen::Isometry3d frame = isometry_of(object.state.pose);
    Eigen::Vector3d anchor = frame.translation();
    if (object.kind == ObjectKind::kBox && positive(object.state.box_size)) {
      anchor = frame * Eigen::Vector3d(0, 0, 0.5 * object.state.box_size.z());  // top face centre
    } else if (object.kind == ObjectKind::kHook) {
      anchor = scene.shapes[scene.shapes.size() - 3].frame.translation();  // handle centre (add_hook's first shape)
    }
    scene.labels.push_back({i, text, color, anchor});
  }
  if (!have_table) {
    Shape table = make_box(Eigen::Isometry3d(Eigen::Translation3d(kTableCentre)), kTableSize,
                           object_color("table", ObjectKind::kTable), -1);
    table.layer = 0;
    scene.shapes.push_back(table);
  }

  // The robot base (always) and the arm.
  for (const auto& g : panda().collision_geometry()) {
    if (g.link != motion::LinkGeometry::kWorld || g.shape != motion::LinkGeometry::kBox) continue;
    scene.shapes.push_back(make_box(g.offset, g.box_size, kBaseColor, -1));
  }
  scene.arm = joints_of(snapshot.arm_joints);
  if (options.draw_arm) {
    if (scene.arm) {
      const double opening = std::isfinite(snapshot.gripper_opening) ? snapshot.gripper_opening : kGripperOpenOpening;
      add_arm(*scene.arm, opening, false, 0, &scene);
    } else {
      scene.notes.push_back("arm not drawn (non-finite joints)");
    }
  }
  int skipped_ghosts = 0;
  int group = 1;
  for (const auto& ghost : options.ghost_arm_joints) {
    const auto joints = joints_of(ghost);
    if (joints) {
      add_arm(*joints, kGripperOpenOpening, true, group++, &scene);
    } else {
      ++skipped_ghosts;
    }
  }
  if (skipped_ghosts > 0) scene.notes.push_back(std::to_string(skipped_ghosts) + " ghost arm(s) with non-finite joints");
  if (scene.arm && finite_pose(snapshot.end_effector)) {
    const double gap = (panda().end_effector_pose(*scene.arm).translation() - snapshot.end_effector.position).norm();
    if (gap > 0.01) scene.notes.push_back("FK(arm_joints) is " + format("%.1f", gap * 100.0) + " cm from end_effector");
  }
  return scene;
}

// --------------------------------------------------------------------------------------------- view drawing

struct ViewContext {
  cv::Mat& image;
  const ViewProjection& projection;
  bool top;
  cv::Rect clip;
};

std::optional<cv::Point2d> pixel(const ViewContext& view, const Eigen::Vector3d& p) {
  const auto q = view.projection.project(p);
  if (!q) return std::nullopt;
  return q->pixel;
}

// Projects a world polyline; points that cannot be projected are dropped.
std::vector<cv::Point2d> pixels(const ViewContext& view, const std::vector<Eigen::Vector3d>& points) {
  std::vector<cv::Point2d> out;
  for (const auto& p : points) {
    if (const auto q = pixel(view, p)) out.push_back(*q);
  }
  return out;
}

constexpr double kOnTable = 0.0005;  // lines on the table are drawn this far above its top

void draw_grid(const ViewContext& view, const Scene& scene) {
  const double x0 = scene.table_centre.x() - 0.5 * scene.table_size.x();
  const double x1 = scene.table_centre.x() + 0.5 * scene.table_size.x();
  const double y0 = scene.table_centre.y() - 0.5 * scene.table_size.y();
  const double y1 = scene.table_centre.y() + 0.5 * scene.table_size.y();
  const double z = scene.table_centre.z() + 0.5 * scene.table_size.z() + kOnTable;
  DrawItem minor, major;
  minor.alpha = 0.16;
  major.alpha = 0.32;
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool is_major) {
    const auto pa = pixel(view, a), pb = pixel(view, b);
    if (!pa || !pb) return;
    (is_major ? major : minor).strokes.push_back({Stroke::kPolyline, {*pa, *pb}, kGridColor.bgr(), 1.0, false});
  };
  // Lines at multiples of 0.1 m inside the table; x = 0 and y = 0 stronger.
  for (int k = static_cast<int>(std::ceil(x0 * 10 - 1e-9)); k <= static_cast<int>(std::floor(x1 * 10 + 1e-9)); ++k) {
    add({k / 10.0, y0, z}, {k / 10.0, y1, z}, k == 0);
  }
  for (int k = static_cast<int>(std::ceil(y0 * 10 - 1e-9)); k <= static_cast<int>(std::floor(y1 * 10 + 1e-9)); ++k) {
    add({x0, k / 10.0, z}, {x1, k / 10.0, z}, k == 0);
  }
  detail::draw_item(view.image, view.clip, minor);
  detail::draw_item(view.image, view.clip, major);
}

// Hatches a polygon (image pixels) with diagonal lines.
void hatch(const ViewContext& view, const std::vector<cv::Point2d>& polygon, const cv::Scalar& color, double spacing,
           double alpha) {
  const cv::Rect r = view.clip & cv::Rect(0, 0, view.image.cols, view.image.rows);
  if (r.empty() || polygon.size() < 3) return;
  cv::Mat roi = view.image(r);
  cv::Mat mask = cv::Mat::zeros(roi.size(), CV_8UC1);
  detail::fill_polygon(mask, cv::Rect(0, 0, mask.cols, mask.rows),
                       [&] {
                         std::vector<cv::Point2d> local;
                         for (const auto& p : polygon) local.emplace_back(p.x - r.x, p.y - r.y);
                         return local;
                       }(),
                       cv::Scalar(255));
  cv::Mat layer = roi.clone();
  for (double c = -roi.rows; c < roi.cols; c += spacing) {
    cv::line(layer, cv::Point(static_cast<int>(c), roi.rows), cv::Point(static_cast<int>(c + roi.rows), 0), color, 1,
             cv::LINE_AA);
  }
  cv::Mat blended;
  cv::addWeighted(layer, alpha, roi, 1.0 - alpha, 0.0, blended);
  blended.copyTo(roi, mask > 127);
}

// The workspace boundary on the table: the x = 0.40 line and the r = 0.70 arc, both cut at the table's long
// edges (y0, y1), as one open polyline: x = 0.40 from y1 to y0 is drawn separately from the arc.
std::vector<std::vector<Eigen::Vector3d>> workspace_boundary(double y0, double y1, double z) {
  const double r = kWorkspaceRadius;
  const double a_max = std::asin(std::clamp(y1 / r, -1.0, 1.0));
  const double a_min = std::asin(std::clamp(y0 / r, -1.0, 1.0));
  const double a_line = std::acos(kWorkspaceXMin / r);  // where the arc meets x = 0.40
  const double lo = std::max(a_min, -a_line), hi = std::min(a_max, a_line);
  std::vector<Eigen::Vector3d> arc;
  const int n = 48;
  for (int i = 0; i <= n; ++i) {
    const double a = lo + (hi - lo) * i / n;
    arc.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  const double ya = std::max(y0, -r * std::sin(a_line)), yb = std::min(y1, r * std::sin(a_line));
  std::vector<Eigen::Vector3d> line = {{kWorkspaceXMin, ya, z}, {kWorkspaceXMin, yb, z}};
  return {line, arc};
}

void draw_zones(const ViewContext& view, const Scene& scene) {
  const double y0 = scene.table_centre.y() - 0.5 * scene.table_size.y();
  const double y1 = scene.table_centre.y() + 0.5 * scene.table_size.y();
  const double z = scene.table_centre.z() + 0.5 * scene.table_size.z() + kOnTable;
  auto rect = [&](double xa, double xb) {
    return pixels(view, {{xa, y0, z}, {xb, y0, z}, {xb, y1, z}, {xa, y1, z}});
  };
  if (view.top) {
    DrawItem operational;
    operational.alpha = 0.18;
    operational.strokes.push_back({Stroke::kFill, rect(kOperationalXMin, kOperationalXMax), kOperationalColor.bgr()});
    detail::draw_item(view.image, view.clip, operational);
    hatch(view, rect(kObstructionXMin, kObstructionXMax), kObstructionColor.bgr(), 9.0, 0.4);
    for (const double x : {kOperationalXMin, kOperationalXMax}) {
      detail::draw_dashed(view.image, view.clip, pixels(view, {{x, y0, z}, {x, y1, z}}), kOperationalColor.bgr(), 1.0,
                          4.0, 4.0);
    }
    for (const double x : {kObstructionXMin, kObstructionXMax}) {
      detail::draw_dashed(view.image, view.clip, pixels(view, {{x, y0, z}, {x, y1, z}}), kObstructionColor.bgr(), 1.0,
                          4.0, 4.0);
    }
  }
  for (const auto& part : workspace_boundary(y0, y1, z)) {
    detail::draw_dashed(view.image, view.clip, pixels(view, part), kWorkspaceColor.bgr(), view.top ? 2.0 : 1.5, 9.0,
                        5.0);
  }
}

// The zone legend under the top view's title.
void draw_zone_legend(const ViewContext& view) {
  const cv::Rect& v = view.clip;
  const int y = v.y + 38;
  int x = v.x + 10;
  const double scale = 0.38;
  const cv::Scalar text = colors::kText.bgr();
  // workspace: a dashed green line
  detail::draw_dashed(view.image, v, {{x + 0.0, y - 4.0}, {x + 26.0, y - 4.0}}, kWorkspaceColor.bgr(), 2.0, 7.0, 4.0);
  x += 32;
  x += detail::put_text(view.image, v, "workspace x>=0.40, r<0.70", cv::Point(x, y), scale, text, 1).size.width + 16;
  // operational: a tinted swatch
  const cv::Rect swatch1(x, y - 10, 20, 11);
  detail::blend_rect(view.image, swatch1, kOperationalColor.bgr(), 0.35);
  cv::rectangle(view.image, swatch1, kOperationalColor.bgr(), 1);
  x += 26;
  x += detail::put_text(view.image, v, "operational 0.50-0.60", cv::Point(x, y), scale, text, 1).size.width + 16;
  // obstruction: a hatched swatch
  const cv::Rect swatch2(x, y - 10, 20, 11);
  hatch(ViewContext{view.image, view.projection, view.top, swatch2},
        {{swatch2.x - 1.0, swatch2.y - 1.0}, {swatch2.x + 21.0, swatch2.y - 1.0}, {swatch2.x + 21.0, swatch2.y + 12.0},
         {swatch2.x - 1.0, swatch2.y + 12.0}},
        kObstructionColor.bgr(), 5.0, 0.8);
  cv::rectangle(view.image, swatch2, kObstructionColor.bgr(), 1);
  x += 26;
  detail::put_text(view.image, v, "obstruction 0.575-0.70", cv::Point(x, y), scale, text, 1, v.x + v.width - x - 4.0);
}

// A frame triad: x red, y green, z blue. Axes that project shorter than 3 px (seen end-on) are left out.
void draw_triad(const ViewContext& view, const Eigen::Isometry3d& frame, double length, double width, bool letters) {
  const auto o = pixel(view, frame.translation());
  if (!o) return;
  const Color colors_xyz[3] = {kAxisX, kAxisY, kAxisZ};
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const auto e = pixel(view, frame * Eigen::Vector3d(Eigen::Vector3d::Unit(k) * length));
    if (!e) continue;
    const double n = std::hypot(e->x - o->x, e->y - o->y);
    if (n < 3.0) continue;
    detail::draw_arrow(view.image, view.clip, *o, *e, colors_xyz[k].bgr(), width, std::min(9.0, 0.35 * n));
    if (letters) {
      const cv::Point2d d = (*e - *o) / n;
      detail::put_text(view.image, view.clip, names[k],
                       cv::Point(static_cast<int>(e->x + 7 * d.x - 4), static_cast<int>(e->y + 7 * d.y + 5)), 0.45,
                       colors_xyz[k].bgr(), 1);
    }
  }
}

void draw_trace(const ViewContext& view, const std::vector<Eigen::Vector3d>& trace) {
  const std::vector<cv::Point2d> points = pixels(view, trace);
  if (points.empty()) return;
  const cv::Scalar color = colors::kTrace.bgr();
  detail::draw_polyline(view.image, view.clip, points, false, color, 2.0);
  if (points.size() <= 200) {
    for (const auto& p : points) detail::draw_disc(view.image, view.clip, p, 2.5, color);
  }
  detail::draw_circle(view.image, view.clip, points.front(), 6.0, color, 2.0);
  if (points.size() >= 2) {
    detail::draw_arrow(view.image, view.clip, points[points.size() - 2], points.back(), color, 2.0, 12.0);
  }
}

// Object names beside their drawings, avoiding each other and other objects where possible.
struct ExtraLabel {
  std::string text;
  cv::Point2d anchor;
};

void draw_labels(const ViewContext& view, const Scene& scene, const std::vector<DrawItem>& items,
                 const std::vector<ExtraLabel>& extra) {
  struct Box {
    std::string text;
    Color color;
    cv::Rect2d target;
    std::optional<cv::Point2d> anchor;
  };
  std::vector<Box> boxes;
  for (const auto& label : scene.labels) {
    cv::Rect2d target;
    bool found = false;
    for (const auto& item : items) {
      if (item.owner != label.owner) continue;
      const cv::Rect2d b = item.bounds();
      target = found ? (target | b) : b;
      found = true;
    }
    if (found) boxes.push_back({label.text, label.color, target, pixel(view, label.anchor)});
  }
  for (const auto& e : extra) {
    boxes.push_back({e.text, colors::kText, cv::Rect2d(e.anchor.x - 4, e.anchor.y - 4, 8, 8), e.anchor});
  }

  const double scale = 0.42;
  const cv::Rect2d area(view.clip.x + 2, view.clip.y + 22, view.clip.width - 4, view.clip.height - 24);
  std::vector<cv::Rect2d> placed;
  for (const auto& box : boxes) {
    const detail::FittedText text = detail::fit_text(box.text, 0.45 * view.clip.width, scale, 0.3);
    const double w = text.size.width + 8, h = text.size.height + text.baseline + 6;
    const cv::Rect2d& t = box.target;
    const double cx = t.x + 0.5 * t.width, cy = t.y + 0.5 * t.height;
    const double gap = 6.0;
    const std::vector<cv::Point2d> corners = {
        {t.x + t.width + gap, cy - 0.5 * h},      // right
        {t.x - gap - w, cy - 0.5 * h},            // left
        {cx - 0.5 * w, t.y - gap - h},            // above
        {cx - 0.5 * w, t.y + t.height + gap},     // below
        {t.x + t.width + gap, t.y - gap - h},     // above right
        {t.x - gap - w, t.y - gap - h},           // above left
        {t.x + t.width + gap, t.y + t.height + gap},
        {t.x - gap - w, t.y + t.height + gap},
        {t.x + t.width + 3 * gap, cy - 1.5 * h},  // farther out
        {t.x - 3 * gap - w, cy + 0.5 * h},
    };
    auto overlaps = [&](const cv::Rect2d& r, bool with_objects) {
      for (const auto& p : placed) {
        if ((p & r).area() > 0.0) return true;
      }
      if (with_objects) {
        for (const auto& other : boxes) {
          if ((other.target & r).area() > 0.0) return true;
        }
      }
      return false;
    };
    auto inside = [&](const cv::Rect2d& r) { return (r & area).area() >= r.area() - 1e-6; };
    std::optional<cv::Rect2d> chosen;
    for (const bool with_objects : {true, false}) {
      for (const auto& c : corners) {
        const cv::Rect2d r(c.x, c.y, w, h);
        if (inside(r) && !overlaps(r, with_objects)) {
          chosen = r;
          break;
        }
      }
      if (chosen) break;
    }
    if (!chosen) chosen = cv::Rect2d(corners[0].x, corners[0].y, w, h);
    placed.push_back(*chosen);
    const cv::Rect r(static_cast<int>(std::lround(chosen->x)), static_cast<int>(std::lround(chosen->y)),
                     static_cast<int>(std::lround(w)), static_cast<int>(std::lround(h)));
    if (box.anchor) {
      // A leader line from the nearest point of the label to the anchor on the object.
      const cv::Point2d a = *box.anchor;
      const cv::Point2d near(std::clamp(a.x, chosen->x, chosen->x + w), std::clamp(a.y, chosen->y, chosen->y + h));
      const cv::Scalar leader = detail::shade(box.color, 0.6);
      if (std::hypot(near.x - a.x, near.y - a.y) > 4.0) detail::draw_line(view.image, view.clip, near, a, leader, 1.0);
      detail::draw_disc(view.image, view.clip, a, 2.5, leader);
    }
    detail::blend_rect(view.image, r & view.clip, cv::Scalar(255, 255, 255), 0.82);
    cv::rectangle(view.image(view.clip), r - view.clip.tl(), detail::shade(box.color, 0.8), 1, cv::LINE_AA);
    detail::put_text(view.image, view.clip, text, cv::Point(r.x + 4, r.y + 3 + text.size.height),
                     colors::kText.bgr(), 1);
  }
}

void draw_top_chrome(const ViewContext& view, const TopViewProjection& top) {
  const cv::Rect& v = view.clip;
  const cv::Scalar dark = colors::kText.bgr();
  const cv::Scalar muted = kMutedText.bgr();
  detail::put_text(view.image, v, "TOP VIEW  (x up, y left, grid 0.1 m)", cv::Point(v.x + 8, v.y + 18), 0.5, dark, 1);
  // x ticks along the left edge, y ticks along the bottom edge, every 0.2 m.
  for (int k = -10; k <= 20; k += 2) {
    const double x = k / 10.0;
    const cv::Point2d p = top.world_to_pixel({x, 0, 0});
    if (p.y < v.y + 100 || p.y > v.y + v.height - 50) continue;  // clear of the legend, the axis names
    detail::put_text(view.image, v, format("%.1f", x), cv::Point(v.x + 6, static_cast<int>(p.y + 4)), 0.36, muted, 1);
  }
  for (int k = -10; k <= 10; k += 2) {
    const double y = k / 10.0;
    const cv::Point2d p = top.world_to_pixel({0, y, 0});
    if (p.x < v.x + 60 || p.x > v.x + v.width - 20) continue;
    const double bottom = v.y + v.height - 1.0;
    detail::draw_line(view.image, v, {p.x, bottom - 6.0}, {p.x, bottom}, muted, 1.0);
    detail::put_text(view.image, v, format("%.1f", y), cv::Point(static_cast<int>(p.x - 10), static_cast<int>(bottom - 9)),
                     0.36, muted, 1);
  }
  // Axis names with arrows.
  detail::draw_arrow(view.image, v, {v.x + 16.0, v.y + 92.0}, {v.x + 16.0, v.y + 60.0}, dark, 1.5, 7.0);
  detail::put_text(view.image, v, "x [m]", cv::Point(v.x + 24, v.y + 72), 0.4, dark, 1);
  detail::draw_arrow(view.image, v, {v.x + 44.0, v.y + v.height - 26.0}, {v.x + 14.0, v.y + v.height - 26.0}, dark,
                     1.5, 7.0);
  detail::put_text(view.image, v, "y [m]", cv::Point(v.x + 48, v.y + v.height - 22), 0.4, dark, 1);
  // Scale bar, bottom right: 0.2 m.
  const double bar = 0.2 * top.pixels_per_metre({0, 0, 0});
  const double x1 = v.x + v.width - 16.0, x0 = x1 - bar, y = v.y + v.height - 30.0;
  detail::draw_line(view.image, v, {x0, y}, {x1, y}, dark, 2.0);
  detail::draw_line(view.image, v, {x0, y - 5}, {x0, y + 5}, dark, 1.5);
  detail::draw_line(view.image, v, {x1, y - 5}, {x1, y + 5}, dark, 1.5);
  detail::draw_line(view.image, v, {0.5 * (x0 + x1), y - 3}, {0.5 * (x0 + x1), y + 3}, dark, 1.0);
  detail::put_text(view.image, v, "0.2 m", cv::Point(static_cast<int>(0.5 * (x0 + x1) - 18), static_cast<int>(y - 8)),
                   0.42, dark, 1);
}

void draw_view(cv::Mat& image, const ViewProjection& projection, bool top, const Scene& scene,
               const WorldSnapshot& snapshot, const RenderOptions& options) {
  const ViewContext view{image, projection, top, projection.viewport()};
  image(view.clip).setTo(colors::kBackground.bgr());
  const detail::Lighting lighting;
  std::vector<DrawItem> table_items, items;
  for (const auto& shape : scene.shapes) {
    detail::add_shape(shape, projection, top, lighting, shape.layer == 0 ? &table_items : &items);
  }
  detail::draw_items(image, view.clip, table_items);
  if (options.draw_grid) draw_grid(view, scene);
  if (options.draw_zones) draw_zones(view, scene);
  // Translucent groups (the arm in the top view, ghost arms) go on after the solid items, one layer each.
  std::vector<DrawItem> solid;
  std::map<int, std::vector<DrawItem>> groups;
  for (const auto& item : items) {
    if (item.group >= 0 && item.alpha < 1.0) {
      groups[item.group].push_back(item);
    } else {
      solid.push_back(item);
    }
  }
  detail::draw_items(image, view.clip, solid);
  for (auto& [id, members] : groups) {
    const double alpha = members.front().alpha;
    detail::draw_group(image, view.clip, std::move(members), alpha);
  }

  std::vector<ExtraLabel> extra_labels;
  if (!options.trace.empty()) draw_trace(view, options.trace);
  draw_triad(view, Eigen::Isometry3d::Identity(), 0.15, 2.0, true);
  if (finite_pose(snapshot.end_effector)) {
    const Eigen::Isometry3d ee = isometry_of(snapshot.end_effector);
    draw_triad(view, ee, 0.07, 2.0, false);
    if (const auto p = pixel(view, ee.translation())) {
      detail::draw_disc(image, view.clip, *p, 3.5, colors::kText.bgr());
      extra_labels.push_back({"ee", *p});
    }
  }
  if (options.draw_labels) draw_labels(view, scene, items, extra_labels);
  if (top) {
    draw_top_chrome(view, static_cast<const TopViewProjection&>(projection));
    if (options.draw_zones) draw_zone_legend(view);
  } else {
    detail::put_text(image, view.clip, "OBLIQUE VIEW  (camera front-right, table grid 0.1 m)",
                     cv::Point(view.clip.x + 8, view.clip.y + 18), 0.5, colors::kText.bgr(), 1);
  }
}

// ------------------------------------------------------------------------------------------ header, footer

std::string joint_text(const std::array<double, 7>& q) {
  std::string text = "q [";
  for (int i = 0; i < 7; ++i) {
    text += format("%.2f", q[i]);
    if (i < 6) text += ' ';
  }
  return text + "]";
}

void draw_header(cv::Mat& image, const SceneLayout& layout, const RenderOptions& options) {
  if (layout.header.height <= 0) return;
  image(layout.header).setTo(cv::Scalar(255, 255, 255));
  const double max_width = layout.header.width - 20.0;
  const std::string title = options.title.empty() ? "STAP scene" : options.title;
  const int line1 = std::min(layout.header.height - 4, 23);
  detail::put_text(image, layout.header, title, cv::Point(10, line1), 0.62, colors::kText.bgr(), 2, max_width, 0.4);
  if (!options.subtitle.empty() && layout.header.height >= 40) {
    cv::Scalar color = kMutedText.bgr();
    int thickness = 1;
    if (options.subtitle_style == TextStyle::kSuccess) color = colors::kSuccess.bgr();
    if (options.subtitle_style == TextStyle::kFailure) {
      color = colors::kFailure.bgr();
      thickness = 2;
    }
    detail::put_text(image, layout.header, options.subtitle, cv::Point(10, std::min(layout.header.height - 6, 47)),
                     0.55, color, thickness, max_width, 0.35);
  }
  cv::line(image, cv::Point(0, layout.header.y + layout.header.height - 1),
           cv::Point(layout.header.width - 1, layout.header.y + layout.header.height - 1), cv::Scalar(200, 200, 200));
}

void draw_footer(cv::Mat& image, const SceneLayout& layout, const WorldSnapshot& snapshot, const Scene& scene) {
  if (layout.footer.height <= 0) return;
  image(layout.footer).setTo(cv::Scalar(255, 255, 255));
  cv::line(image, layout.footer.tl(), cv::Point(layout.footer.width - 1, layout.footer.y), cv::Scalar(200, 200, 200));
  std::string text;
  if (finite_pose(snapshot.end_effector)) {
    const Eigen::Vector3d& p = snapshot.end_effector.position;
    text = "ee (" + format("%.3f", p.x()) + ", " + format("%.3f", p.y()) + ", " + format("%.3f", p.z()) + ") yaw " +
           format("%.1f", yaw_of(snapshot.end_effector.orientation) * 180.0 / M_PI) + " deg";
  } else {
    text = "ee (non-finite)";
  }
  text += "  |  gripper " + format("%.3f", snapshot.gripper_opening) + " m";
  text += "  |  holding: " + (snapshot.held_object.empty() ? std::string("nothing") : snapshot.held_object);
  text += "  |  " + joint_text(snapshot.arm_joints);
  const int baseline = layout.footer.y + std::min(layout.footer.height - 6, 19);
  const detail::FittedText main =
      detail::put_text(image, layout.footer, text, cv::Point(10, baseline), 0.44, colors::kText.bgr(), 1,
                       layout.footer.width - 20.0, 0.34);
  if (!scene.notes.empty()) {
    std::string notes;
    for (const auto& n : scene.notes) notes += (notes.empty() ? "" : "; ") + n;
    const double x = 10.0 + main.size.width + 16.0;
    detail::put_text(image, layout.footer, notes, cv::Point(static_cast<int>(x), baseline), 0.44,
                     cv::Scalar(0, 90, 200), 1, layout.footer.width - x - 10.0, 0.3);
  }
}

void validate(const RenderOptions& options) {
  auto check = [](bool ok, const std::string& what) {
    if (!ok) throw InvalidArgumentError("RenderOptions: " + what);
  };
  check(options.view_width >= 16 && options.view_width <= 8192,
        "view_width must be in [16, 8192], got " + std::to_string(options.view_width));
  check(options.view_height >= 16 && options.view_height <= 8192,
        "view_height must be in [16, 8192], got " + std::to_string(options.view_height));
  check(options.header_height >= 0 && options.header_height <= 1024,
        "header_height must be in [0, 1024], got " + std::to_string(options.header_height));
  check(options.footer_height >= 0 && options.footer_height <= 1024,
        "footer_height must be in [0, 1024], got " + std::to_string(options.footer_height));
  check(std::isfinite(options.top_view_scale) && options.top_view_scale > 0.0,
        "top_view_scale must be positive and finite");
  check(options.top_view_center.allFinite(), "top_view_center must be finite");
}

}  // namespace

cv::Mat render_scene(const WorldSnapshot& snapshot, const RenderOptions& options) {
  validate(options);
  const SceneLayout layout = scene_layout(options);
  const TopViewProjection top(options);
  const ObliqueProjection oblique(options);  // validates the camera
  cv::Mat image(layout.image, CV_8UC3, colors::kBackground.bgr());
  const Scene scene = build_scene(snapshot, options);
  draw_view(image, top, true, scene, snapshot, options);
  draw_view(image, oblique, false, scene, snapshot, options);
  cv::line(image, cv::Point(layout.oblique_view.x, layout.oblique_view.y),
           cv::Point(layout.oblique_view.x, layout.oblique_view.y + layout.oblique_view.height - 1),
           cv::Scalar(170, 170, 170), 1);
  draw_header(image, layout, options);
  draw_footer(image, layout, snapshot, scene);
  if (options.subtitle_style == TextStyle::kFailure) {
    cv::rectangle(image, cv::Rect(0, 0, image.cols, image.rows), colors::kFailure.bgr(), 4);
  }
  return image;
}

}  // namespace stap::render
