#include "stap_sim/predicates.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "stap_core/errors.hpp"

namespace stap::sim {
namespace {

// Shape constants of the reference objects (objects.py), used when a state leaves a feature at zero.
constexpr double kRadius = 0.02;          // hook cylinder radius
constexpr double kHandleLength = 0.38;
constexpr double kHeadLength = 0.2;
constexpr double kRackX = 0.22, kRackY = 0.32, kRackZ = 0.16, kRackT = 0.01;
constexpr double kTableX = 1.2, kTableY = 0.9, kTableZ = 0.05;
// Inhand grasp rule (reference Inhand.generate_grasp_pose): the grasp lies within this of the handle axis.
constexpr double kMaxGraspOffset = 0.01;

std::string fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", v);
  return buffer;
}

bool is_identifier(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

const char* kinds_text(ArgumentKinds kinds) {
  switch (kinds) {
    case ArgumentKinds::kAny: return "any object";
    case ArgumentKinds::kMovable: return "a movable object (not the table)";
    case ArgumentKinds::kRack: return "a rack";
    case ArgumentKinds::kHook: return "a hook";
    case ArgumentKinds::kSupport: return "a support (the table, a rack or a box)";
  }
  return "?";
}

bool kind_accepted(ArgumentKinds kinds, ObjectKind kind) {
  switch (kinds) {
    case ArgumentKinds::kAny: return true;
    case ArgumentKinds::kMovable: return kind != ObjectKind::kTable;
    case ArgumentKinds::kRack: return kind == ObjectKind::kRack;
    case ArgumentKinds::kHook: return kind == ObjectKind::kHook;
    case ArgumentKinds::kSupport:
      return kind == ObjectKind::kTable || kind == ObjectKind::kRack || kind == ObjectKind::kBox;
  }
  return false;
}

// ---- 2-D helpers ---------------------------------------------------------------------------------------

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i > 0; --i) {  // upper chain
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// Separating-axis test for two convex point sets; axes are the edge normals of both (a 2-point set
// contributes its one normal). Touching counts as intersecting.
bool convex_sets_intersect(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  if (a.empty() || b.empty()) return false;
  const auto separated_along_edges = [](const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& a1,
                                        const std::vector<Eigen::Vector2d>& b1) {
    const std::size_t n = p.size();
    const std::size_t edges = n == 2 ? 1 : n;
    for (std::size_t i = 0; i < edges && n >= 2; ++i) {
      const Eigen::Vector2d e = p[(i + 1) % n] - p[i];
      const Eigen::Vector2d axis(-e.y(), e.x());
      if (axis.squaredNorm() == 0.0) continue;
      double amin = std::numeric_limits<double>::infinity(), amax = -amin, bmin = amin, bmax = -amin;
      for (const auto& v : a1) { const double d = axis.dot(v); amin = std::min(amin, d); amax = std::max(amax, d); }
      for (const auto& v : b1) { const double d = axis.dot(v); bmin = std::min(bmin, d); bmax = std::max(bmax, d); }
      if (amax < bmin || bmax < amin) return true;
    }
    return false;
  };
  if (separated_along_edges(a, a, b) || separated_along_edges(b, a, b)) return false;
  if (a.size() == 1 && b.size() == 1) return a[0] == b[0];
  return true;
}

// ---- 3-D helpers ---------------------------------------------------------------------------------------

double point_box_distance(const Eigen::Vector3d& p, const OrientedBox& box) {
  const Eigen::Vector3d local = box.rotation.transpose() * (p - box.center);
  const Eigen::Vector3d outside = (local.cwiseAbs() - box.half).cwiseMax(0.0);
  return outside.norm();
}

// Closest distance between segments p1–q1 and p2–q2 (Ericson, Real-Time Collision Detection §5.1.9).
double segment_distance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                        const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  constexpr double kEps = 1e-18;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

std::array<Eigen::Vector3d, 8> corners(const OrientedBox& box) {
  std::array<Eigen::Vector3d, 8> out;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    out[i] = box.center + box.rotation * sign.cwiseProduct(box.half);
  }
  return out;
}

// Separating-axis overlap test of two oriented boxes (15 axes).
bool boxes_overlap(const OrientedBox& a, const OrientedBox& b) {
  const Eigen::Matrix3d r = a.rotation.transpose() * b.rotation;  // b's axes in a's frame
  const Eigen::Vector3d t = a.rotation.transpose() * (b.center - a.center);
  const Eigen::Matrix3d abs_r = r.cwiseAbs().array() + 1e-12;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > a.half[i] + abs_r.row(i).dot(b.half)) return false;
  }
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(r.col(j))) > a.half.dot(abs_r.col(j)) + b.half[j]) return false;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = a.half[i1] * abs_r(i2, j) + a.half[i2] * abs_r(i1, j);
      const double rb = b.half[j1] * abs_r(i, j2) + b.half[j2] * abs_r(i, j1);
      if (std::abs(t[i2] * r(i1, j) - t[i1] * r(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

Eigen::AlignedBox3d box_aabb(const OrientedBox& box) {
  const Eigen::Vector3d extent = box.rotation.cwiseAbs() * box.half;
  return Eigen::AlignedBox3d(box.center - extent, box.center + extent);
}

double aabb_gap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const Eigen::Vector3d gap = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0);
  return gap.norm();
}

// ---- scene helpers -------------------------------------------------------------------------------------

const SceneObject* find(const std::vector<SceneObject>& objects, const std::string& name) {
  for (const SceneObject& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

bool state_has(const PredicateContext& c, const std::string& name, const std::string& arg0) {
  if (c.state == nullptr) return false;
  return std::any_of(c.state->begin(), c.state->end(), [&](const Predicate& p) {
    return p.name == name && !p.args.empty() && p.args[0] == arg0;
  });
}

struct Planar {
  double x, y, r;
};
Planar planar(const SceneObject& o) {
  const Eigen::Vector3d& p = o.state.pose.position;
  return {p.x(), p.y(), std::hypot(p.x(), p.y())};
}

bool in_workspace(const SceneObject& o, const PredicateOptions& opt) {
  const Planar p = planar(o);
  return p.x >= opt.workspace_x_min && p.r < opt.workspace_radius;
}
bool beyond_workspace(const SceneObject& o, const PredicateOptions& opt) {
  return planar(o).r >= opt.workspace_radius;
}

// a's bottom is above b's top, within the aabb epsilon (utils.is_above).
bool above(const SceneObject& a, const SceneObject& b, const PredicateOptions& opt) {
  return world_aabb(a).min().z() > world_aabb(b).max().z() - opt.aabb_epsilon;
}

bool footprints_intersect(const SceneObject& a, const SceneObject& b) {
  return polygons_intersect(footprint(a), footprint(b));
}

bool under(const SceneObject& a, const SceneObject& b, const PredicateOptions& opt) {
  if (b.kind != ObjectKind::kRack || a.kind == ObjectKind::kTable) return false;
  return !above(a, b, opt) && footprints_intersect(a, b);
}

double size_xy_max(const SceneObject& o) {
  const auto bounds = object_local_bounds(o);
  const Eigen::Vector3d size = bounds.second - bounds.first;
  return std::max(size.x(), size.y());
}

// Spacing of free() for a kind pair (reference Free.DISTANCE_MIN), or a negative value when unconstrained.
double free_spacing(ObjectKind a, ObjectKind b) {
  if (a > b) std::swap(a, b);
  if (a == ObjectKind::kBox && b == ObjectKind::kBox) return 0.05;
  if (a == ObjectKind::kBox && b == ObjectKind::kHook) return 0.05;
  if (a == ObjectKind::kBox && b == ObjectKind::kRack) return 0.1;
  if (a == ObjectKind::kHook && b == ObjectKind::kRack) return 0.1;
  return -1.0;
}

PredicateResult ok() { return {true, {}}; }
PredicateResult no(std::string reason) { return {false, std::move(reason)}; }

PredicateResult eval_zone(const std::string& name, const SceneObject& o, const PredicateOptions& opt) {
  const Planar p = planar(o);
  const std::string where = o.name + " at x " + fmt(p.x) + ", r " + fmt(p.r);
  const bool inside_radius = p.r < opt.workspace_radius;
  if (name == "inworkspace") {
    return in_workspace(o, opt) ? ok() : no(where + " (needs x >= " + fmt(opt.workspace_x_min) + ", r < " +
                                             fmt(opt.workspace_radius) + ")");
  }
  if (name == "beyondworkspace") {
    return beyond_workspace(o, opt) ? ok() : no(where + " (needs r >= " + fmt(opt.workspace_radius) + ")");
  }
  if (name == "inoperationalzone") {
    const bool v = p.x >= opt.operational_x_min && p.x < opt.operational_x_max && inside_radius;
    return v ? ok() : no(where + " (needs " + fmt(opt.operational_x_min) + " <= x < " + fmt(opt.operational_x_max) +
                         ", r < " + fmt(opt.workspace_radius) + ")");
  }
  if (name == "inobstructionzone") {
    const bool v = p.x >= opt.obstruction_x_min && inside_radius;
    return v ? ok() : no(where + " (needs x >= " + fmt(opt.obstruction_x_min) + ", r < " + fmt(opt.workspace_radius) + ")");
  }
  if (name == "incollisionzone") {
    const bool v = p.x >= opt.workspace_x_min && p.x < opt.operational_x_min && inside_radius;
    return v ? ok() : no(where + " (needs " + fmt(opt.workspace_x_min) + " <= x < " + fmt(opt.operational_x_min) +
                         ", r < " + fmt(opt.workspace_radius) + ")");
  }
  // inoodzone
  return p.x < opt.table_x_min ? ok() : no(where + " (needs x < " + fmt(opt.table_x_min) + ")");
}

PredicateResult eval_on(const SceneObject& a, const SceneObject& b, const PredicateContext& c) {
  const PredicateOptions& opt = c.options;
  if (a.name == c.held_object) return no(a.name + " is held");
  const double bottom = world_aabb(a).min().z();
  const double top = world_aabb(b).max().z();
  if (!(bottom > top - opt.aabb_epsilon)) {
    return no(a.name + "'s bottom z " + fmt(bottom) + " is not above " + b.name + "'s top z " + fmt(top));
  }
  if (!footprints_intersect(a, b)) return no(a.name + " is not over " + b.name);
  if (!(std::abs(bottom - top) < opt.on_distance)) {
    return no(a.name + "'s bottom is " + fmt(bottom - top) + " m above " + b.name + " (max " + fmt(opt.on_distance) + ")");
  }
  if (!state_has(c, "tippable", a.name) && !is_upright(a, opt.upright_cos)) return no(a.name + " is not upright");
  return ok();
}

PredicateResult eval_free(const SceneObject& o, const std::vector<SceneObject>& objects, const PredicateContext& c) {
  const PredicateOptions& opt = c.options;
  const bool o_infront = state_has(c, "infront", o.name);
  for (const SceneObject& other : objects) {
    if (other.name == o.name || other.name == c.held_object) continue;
    if (other.kind == ObjectKind::kRack && under(o, other, opt)) return no(o.name + " is under " + other.name);
    double spacing = free_spacing(o.kind, other.kind);
    if (spacing < 0.0) continue;
    if ((other.kind == ObjectKind::kRack && state_has(c, "beyondworkspace", other.name)) || o_infront ||
        state_has(c, "infront", other.name)) {
      spacing = 0.04;
    }
    if (above(o, other, opt)) continue;
    const double d = object_distance(o, other);
    if (d < spacing) {
      return no(o.name + " is " + fmt(d) + " m from " + other.name + " (min " + fmt(spacing) + ")");
    }
  }
  return ok();
}

PredicateResult eval_nonblocking(const SceneObject& a, const SceneObject& b, const PredicateContext& c) {
  const PredicateOptions& opt = c.options;
  std::vector<Eigen::Vector2d> hull = footprint(b);
  double scale = 0.0;
  const bool b_in = in_workspace(b, opt), b_beyond = beyond_workspace(b, opt);
  if (a.kind == ObjectKind::kBox && b.kind == ObjectKind::kRack) scale = b_in ? 3.0 : b_beyond ? 1.5 : 1.0;
  if (a.kind == ObjectKind::kBox && b.kind == ObjectKind::kBox) scale = (b_in || b_beyond) ? 3.0 : 1.0;
  if (a.kind == ObjectKind::kRack && b.kind == ObjectKind::kHook) scale = (b_in || b_beyond) ? 0.25 : 1.0;
  if (scale > 0.0 && !hull.empty()) {
    const double margin = scale * size_xy_max(a);
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& v : hull) centre += v;
    centre /= static_cast<double>(hull.size());
    for (auto& v : hull) {
      const Eigen::Vector2d d = v - centre;
      v += margin * Eigen::Vector2d(d.x() > 0 ? 1.0 : d.x() < 0 ? -1.0 : 0.0, d.y() > 0 ? 1.0 : d.y() < 0 ? -1.0 : 0.0);
    }
    hull = convex_hull(hull);
  }
  const Eigen::Vector2d target = a.state.pose.position.head<2>();
  if (segment_intersects_polygon(Eigen::Vector2d::Zero(), target, hull)) {
    return no("the line from the base to " + a.name + " crosses " + b.name +
              (scale > 0.0 ? " (grown by " + fmt(scale * size_xy_max(a)) + " m)" : std::string()));
  }
  return ok();
}

PredicateResult eval_aligned(const SceneObject& o, const PredicateOptions& opt) {
  const double mean = (o.kind == ObjectKind::kRack && in_workspace(o, opt)) ? 0.5 * M_PI : 0.0;
  const double error = std::abs(wrap_angle(object_yaw(o) - mean));
  if (error <= opt.aligned_max_angle + opt.aligned_slack) return ok();
  return no(o.name + "'s yaw " + fmt(object_yaw(o)) + " is " + fmt(error) + " rad from " + fmt(mean));
}

PredicateResult eval_poslimit(const SceneObject& o, const PredicateOptions& opt) {
  const Eigen::Vector2d xy = o.state.pose.position.head<2>();
  const std::array<Eigen::Vector2d, 2> targets{Eigen::Vector2d(0.44, -0.33), Eigen::Vector2d(0.82, 0.0)};
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : targets) best = std::min(best, (xy - t).cwiseAbs().maxCoeff());
  if (best <= opt.poslimit_eps + opt.poslimit_slack) return ok();
  return no(o.name + " at (" + fmt(xy.x()) + ", " + fmt(xy.y()) + ") is " + fmt(best) +
            " m from both rack positions (0.44, -0.33) and (0.82, 0.00)");
}

PredicateResult eval_grasp(const std::string& name, const SceneObject& hook, const PredicateContext& c) {
  if (c.held_object != hook.name) return no(hook.name + " is not held");
  const double head = hook.state.head_length > 0 ? hook.state.head_length : kHeadLength;
  const double sign = hook.state.handle_y > 0 ? 1.0 : -1.0;
  const double handle_axis_y = sign * ((head + kRadius) / 2 - kRadius);
  // The end-effector point in the hook frame.
  const Eigen::Vector3d grasp = c.grasp_transform.isometry().inverse().translation();
  const double slack = c.options.grasp_slack;
  if (std::abs(grasp.y() - handle_axis_y) > kMaxGraspOffset + slack) {
    return no(hook.name + " is not held by its handle (grasp y " + fmt(grasp.y()) + ", handle at " + fmt(handle_axis_y) + ")");
  }
  if (name == "handlegrasp" && grasp.x() > slack) return no(hook.name + " is held on the head side (x " + fmt(grasp.x()) + ")");
  if (name == "upperhandlegrasp" && grasp.x() < -slack) {
    return no(hook.name + " is held on the tail side (x " + fmt(grasp.x()) + ")");
  }
  return ok();
}

}  // namespace

// ---- Predicate ----------------------------------------------------------------------------------------------

std::string Predicate::to_string() const {
  std::string s = name + "(";
  for (std::size_t i = 0; i < args.size(); ++i) s += (i ? ", " : "") + args[i];
  return s + ")";
}

Predicate parse_predicate(std::string_view text) {
  const std::string_view body = trim(text);
  const std::string quoted = "'" + std::string(text) + "'";
  const std::size_t open = body.find('(');
  if (open == std::string_view::npos || body.back() != ')') {
    throw InvalidArgumentError(quoted + " is not of the form name(arg, ...)");
  }
  Predicate p;
  p.name = std::string(trim(body.substr(0, open)));
  if (!is_identifier(p.name)) throw InvalidArgumentError(quoted + ": '" + p.name + "' is not a valid name");
  const std::string_view inner = trim(body.substr(open + 1, body.size() - open - 2));
  if (inner.find_first_of("()") != std::string_view::npos) throw InvalidArgumentError(quoted + ": nested parentheses");
  if (!inner.empty()) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = inner.find(',', start);
      const std::string_view arg = trim(inner.substr(start, comma == std::string_view::npos ? inner.npos : comma - start));
      if (!is_identifier(arg)) {
        throw InvalidArgumentError(quoted + ": argument " + std::to_string(p.args.size() + 1) +
                                   (arg.empty() ? " is empty" : " '" + std::string(arg) + "' is not a valid name"));
      }
      p.args.emplace_back(arg);
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
  }
  return p;
}

const std::vector<PredicateInfo>& predicate_vocabulary() {
  using K = ArgumentKinds;
  static const std::vector<PredicateInfo> vocabulary{
      {"inworkspace", {K::kMovable}, "x >= 0.40 and r < 0.70"},
      {"beyondworkspace", {K::kMovable}, "r >= 0.70"},
      {"inoperationalzone", {K::kMovable}, "0.50 <= x < 0.60 and r < 0.70"},
      {"inobstructionzone", {K::kMovable}, "x >= 0.575 and r < 0.70"},
      {"incollisionzone", {K::kMovable}, "0.40 <= x < 0.50 and r < 0.70"},
      {"inoodzone", {K::kMovable}, "x < 0.28 (beside or behind the base)"},
      {"on", {K::kMovable, K::kSupport}, "a rests on b (upright unless tippable(a))"},
      {"under", {K::kMovable, K::kRack}, "a is below the rack's top, inside its footprint"},
      {"infront", {K::kMovable, K::kRack}, "a is between the robot and the rack, within its y span"},
      {"free", {K::kMovable}, "nothing within the kind-pair spacing around o, o not under a rack"},
      {"nonblocking", {K::kMovable, K::kMovable}, "b does not block the straight line from the base to a"},
      {"aligned", {K::kMovable}, "yaw near the zone's nominal yaw (rack: pi/2 in the workspace, else 0)"},
      {"poslimit", {K::kRack}, "the rack stands at one of its two reference positions"},
      {"tippable", {K::kMovable}, "o may be tipped over (always true)"},
      {"inhand", {K::kMovable}, "the gripper holds o"},
      {"handlegrasp", {K::kHook}, "the hook is held by its handle, on the tail side"},
      {"upperhandlegrasp", {K::kHook}, "the hook is held by its handle, on the head side"},
  };
  return vocabulary;
}

const PredicateInfo* find_predicate(std::string_view name) {
  for (const PredicateInfo& info : predicate_vocabulary()) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

namespace detail {

std::string validate_predicate_shape(const Predicate& predicate, const PredicateInfo** info) {
  *info = find_predicate(predicate.name);
  if (*info == nullptr) {
    std::string known;
    for (const PredicateInfo& i : predicate_vocabulary()) known += (known.empty() ? "" : ", ") + i.name;
    return "unknown predicate '" + predicate.name + "' (known: " + known + ")";
  }
  const std::size_t arity = (*info)->args.size();
  if (predicate.args.size() != arity) {
    return predicate.name + " takes " + std::to_string(arity) + (arity == 1 ? " argument" : " arguments") + ", got " +
           std::to_string(predicate.args.size());
  }
  for (std::size_t i = 0; i < predicate.args.size(); ++i) {
    for (std::size_t j = i + 1; j < predicate.args.size(); ++j) {
      if (predicate.args[i] == predicate.args[j]) return predicate.name + ": '" + predicate.args[i] + "' is repeated";
    }
  }
  return {};
}

std::string check_argument_kind(const PredicateInfo& info, std::size_t index, const std::string& arg,
                                std::optional<ObjectKind> kind) {
  if (!kind) return "unknown object '" + arg + "'";
  if (!kind_accepted(info.args[index], *kind)) {
    return info.name + ": argument " + std::to_string(index + 1) + " '" + arg + "' must be " +
           kinds_text(info.args[index]) + ", it is a " + stap::to_string(*kind);
  }
  return {};
}

}  // namespace detail

// ---- evaluation -------------------------------------------------------------------------------------------

PredicateResult evaluate(const Predicate& predicate, const std::vector<SceneObject>& objects,
                         const PredicateContext& context) {
  const std::string error = validate_predicate(predicate, [&](const std::string& name) -> std::optional<ObjectKind> {
    const SceneObject* o = find(objects, name);
    if (o == nullptr) return std::nullopt;
    return o->kind;
  });
  if (!error.empty()) throw InvalidArgumentError(predicate.to_string() + ": " + error);

  const SceneObject& a = *find(objects, predicate.args[0]);
  const SceneObject* b = predicate.args.size() > 1 ? find(objects, predicate.args[1]) : nullptr;
  const PredicateOptions& opt = context.options;
  const std::string& n = predicate.name;

  if (n == "inworkspace" || n == "beyondworkspace" || n == "inoperationalzone" || n == "inobstructionzone" ||
      n == "incollisionzone" || n == "inoodzone") {
    return eval_zone(n, a, opt);
  }
  if (n == "on") return eval_on(a, *b, context);
  if (n == "under") return under(a, *b, opt) ? ok() : no(a.name + " is not under " + b->name);
  if (n == "infront") {
    const Eigen::AlignedBox3d box = world_aabb(*b);
    const Planar p = planar(a);
    if (!(p.x < box.min().x())) return no(a.name + " at x " + fmt(p.x) + " is not in front of " + b->name + " (x < " + fmt(box.min().x()) + ")");
    if (!(p.y > box.min().y() && p.y < box.max().y())) {
      return no(a.name + " at y " + fmt(p.y) + " is outside " + b->name + "'s y span [" + fmt(box.min().y()) + ", " +
                fmt(box.max().y()) + "]");
    }
    if (under(a, *b, opt)) return no(a.name + " is under " + b->name);
    return ok();
  }
  if (n == "free") return eval_free(a, objects, context);
  if (n == "nonblocking") return eval_nonblocking(a, *b, context);
  if (n == "aligned") return eval_aligned(a, opt);
  if (n == "poslimit") return eval_poslimit(a, opt);
  if (n == "tippable") return ok();
  if (n == "inhand") return context.held_object == a.name ? ok() : no(a.name + " is not held");
  return eval_grasp(n, a, context);  // handlegrasp, upperhandlegrasp
}

bool holds(const Predicate& predicate, const std::vector<SceneObject>& objects, const PredicateContext& context) {
  return evaluate(predicate, objects, context).value;
}

std::vector<std::pair<Predicate, std::string>> unsatisfied(const std::vector<Predicate>& state,
                                                           const std::vector<SceneObject>& objects,
                                                           const PredicateContext& context) {
  std::vector<std::pair<Predicate, std::string>> out;
  for (const Predicate& p : state) {
    PredicateResult r = evaluate(p, objects, context);
    if (!r.value) out.emplace_back(p, std::move(r.reason));
  }
  return out;
}

// ---- geometry -----------------------------------------------------------------------------------------------

std::pair<Eigen::Vector3d, Eigen::Vector3d> object_local_bounds(const SceneObject& object) {
  const ObjectState& s = object.state;
  switch (object.kind) {
    case ObjectKind::kBox: return {-0.5 * s.box_size, 0.5 * s.box_size};
    case ObjectKind::kHook: {
      const double handle = s.handle_length > 0 ? s.handle_length : kHandleLength;
      const double head = s.head_length > 0 ? s.head_length : kHeadLength;
      const Eigen::Vector3d half(0.5 * (handle + kRadius), 0.5 * (head + kRadius), kRadius);
      return {-half, half};
    }
    case ObjectKind::kRack: {
      const Eigen::Vector3d size = s.box_size.minCoeff() > 0 ? s.box_size : Eigen::Vector3d(kRackX, kRackY, kRackZ);
      return {Eigen::Vector3d(-0.5 * size.x(), -0.5 * size.y(), -size.z()),
              Eigen::Vector3d(0.5 * size.x(), 0.5 * size.y(), 0.0)};
    }
    case ObjectKind::kTable: {
      const Eigen::Vector3d half(0.5 * kTableX, 0.5 * kTableY, 0.5 * kTableZ);
      return {-half, half};
    }
  }
  return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

std::vector<OrientedBox> object_boxes(const SceneObject& object) {
  // Boxes in the object frame as (centre, half extents).
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> local;
  const ObjectState& s = object.state;
  switch (object.kind) {
    case ObjectKind::kBox:
    case ObjectKind::kTable: {
      const auto bounds = object_local_bounds(object);
      local.emplace_back(0.5 * (bounds.first + bounds.second), 0.5 * (bounds.second - bounds.first));
      break;
    }
    case ObjectKind::kHook: {
      const double r = kRadius;
      const double handle = s.handle_length > 0 ? s.handle_length : kHandleLength;
      const double head = s.head_length > 0 ? s.head_length : kHeadLength;
      const double sign = s.handle_y > 0 ? 1.0 : -1.0;       // side of the handle along y
      const double handle_y = sign * ((head + r) / 2 - r);    // handle axis
      const double tail_x = -(handle + r) / 2;                // tail end of the handle
      const double joint_x = tail_x + handle;                 // head axis
      local.emplace_back(Eigen::Vector3d(tail_x + handle / 2, handle_y, 0), Eigen::Vector3d(handle / 2, r, r));
      local.emplace_back(Eigen::Vector3d(joint_x, handle_y - sign * head / 2, 0), Eigen::Vector3d(r, head / 2, r));
      local.emplace_back(Eigen::Vector3d(joint_x, handle_y, 0), Eigen::Vector3d(r, r, r));
      break;
    }
    case ObjectKind::kRack: {
      const auto bounds = object_local_bounds(object);
      const Eigen::Vector3d size = bounds.second - bounds.first;
      const double t = kRackT;
      const double leg = size.z() - 2 * t;
      local.emplace_back(Eigen::Vector3d(0, 0, -t / 2), Eigen::Vector3d(size.x() / 2, size.y() / 2, t / 2));
      for (double sx : {-1.0, 1.0}) {
        for (double sy : {-1.0, 1.0}) {
          local.emplace_back(Eigen::Vector3d(sx * (size.x() - t) / 2, sy * (size.y() - t) / 2, -t - leg / 2),
                             Eigen::Vector3d(t / 2, t / 2, leg / 2));
        }
      }
      for (double sy : {-1.0, 1.0}) {
        local.emplace_back(Eigen::Vector3d(0, sy * (size.y() - t) / 2, -size.z() + t / 2),
                           Eigen::Vector3d(size.x() / 2, t / 2, t / 2));
      }
      break;
    }
  }
  const Eigen::Matrix3d rotation = object.state.pose.orientation.normalized().toRotationMatrix();
  std::vector<OrientedBox> out;
  out.reserve(local.size());
  for (const auto& [centre, half] : local) {
    out.push_back({object.state.pose.position + rotation * centre, rotation, half});
  }
  return out;
}

namespace {
OrientedBox bounding_box(const SceneObject& object) {
  const auto bounds = object_local_bounds(object);
  const Eigen::Matrix3d rotation = object.state.pose.orientation.normalized().toRotationMatrix();
  return {object.state.pose.position + rotation * (0.5 * (bounds.first + bounds.second)), rotation,
          0.5 * (bounds.second - bounds.first)};
}
}  // namespace

Eigen::AlignedBox3d world_aabb(const SceneObject& object) { return box_aabb(bounding_box(object)); }

std::vector<Eigen::Vector2d> footprint(const SceneObject& object) {
  std::vector<Eigen::Vector2d> points;
  for (const Eigen::Vector3d& c : corners(bounding_box(object))) points.push_back(c.head<2>());
  return convex_hull(points);
}

double box_distance(const OrientedBox& a, const OrientedBox& b) {
  if (boxes_overlap(a, b)) return 0.0;
  const auto ca = corners(a), cb = corners(b);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : ca) best = std::min(best, point_box_distance(p, b));
  for (const auto& p : cb) best = std::min(best, point_box_distance(p, a));
  // Edges: corner pairs differing in one bit.
  static const std::array<std::pair<int, int>, 12> edges{{{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                                           {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};
  for (const auto& ea : edges) {
    for (const auto& eb : edges) {
      best = std::min(best, segment_distance(ca[ea.first], ca[ea.second], cb[eb.first], cb[eb.second]));
    }
  }
  return best;
}

double object_distance(const SceneObject& a, const SceneObject& b) {
  const std::vector<OrientedBox> boxes_a = object_boxes(a), boxes_b = object_boxes(b);
  double best = std::numeric_limits<double>::infinity();
  for (const OrientedBox& p : boxes_a) {
    const Eigen::AlignedBox3d pa = box_aabb(p);
    for (const OrientedBox& q : boxes_b) {
      if (aabb_gap(pa, box_aabb(q)) >= best) continue;  // the AABB gap bounds the true distance from below
      best = std::min(best, box_distance(p, q));
      if (best == 0.0) return 0.0;
    }
  }
  return best;
}

bool polygons_intersect(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  return convex_sets_intersect(a, b);
}

bool segment_intersects_polygon(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                                const std::vector<Eigen::Vector2d>& polygon) {
  if (p == q) return convex_sets_intersect({p}, polygon);
  return convex_sets_intersect({p, q}, polygon);
}

double object_yaw(const SceneObject& object) { return yaw_of(object.state.pose.orientation); }

bool is_upright(const SceneObject& object, double upright_cos) {
  const Eigen::Vector3d z = object.state.pose.orientation.normalized() * Eigen::Vector3d::UnitZ();
  return z.z() >= upright_cos;
}

}  // namespace stap::sim
