#pragma once

/// @file
/// The symbolic predicates of the table domain (reference §1.3, table/predicates.py) and an independent
/// geometric evaluator for them.
///
/// The evaluator looks only at a list of scene objects (poses + shape features) and, for the in-hand
/// predicates, at what the gripper holds. It shares no code with the scene sampler (scene_generator.hpp):
/// the sampler draws poses from regions, this file decides whether a finished scene satisfies a predicate,
/// and the tests use it to check generated scenes.
///
/// Vocabulary (arity; what holds). Reference constants: workspace x ≥ 0.40 and r = ‖(x, y)‖ < 0.70.
///
/// | predicate                 | true when                                                                 |
/// |---------------------------|---------------------------------------------------------------------------|
/// | inworkspace(o)            | x ≥ 0.40 and r < 0.70                                                      |
/// | beyondworkspace(o)        | r ≥ 0.70                                                                   |
/// | inoperationalzone(o)      | 0.50 ≤ x < 0.60 and r < 0.70                                               |
/// | inobstructionzone(o)      | x ≥ 0.575 and r < 0.70                                                     |
/// | incollisionzone(o)        | 0.40 ≤ x < 0.50 and r < 0.70                                               |
/// | inoodzone(o)              | x < 0.28 (next to or behind the base)                                      |
/// | on(a, b)                  | a above b (min z of a > max z of b − 0.05), footprints intersect, a not     |
/// |                           | held, |min z of a − max z of b| < 0.04, and a upright unless tippable(a)   |
/// | under(a, rack)            | a not above the rack and the footprints intersect                          |
/// | infront(a, rack)          | x < rack min x, rack min y < y < rack max y, and not under(a, rack)        |
/// | free(o)                   | o under no rack, and no other (non-held) object within the spacing of the  |
/// |                           | kind pair unless o is above it: box–box 0.05, box–hook 0.05, box–rack 0.10,|
/// |                           | hook–rack 0.10; 0.04 when the other is a rack with beyondworkspace(rack) in |
/// |                           | the state, or when infront(o, ·) or infront(other, ·) is in the state       |
/// | nonblocking(a, b)         | the segment base (0, 0) → a misses b's footprint grown per axis by          |
/// |                           | scale · max(a's size x, y): (box, rack) 3.0 with the rack in the workspace, |
/// |                           | 1.5 beyond it; (box, box) 3.0; (rack, hook) 0.25; otherwise not grown       |
/// | aligned(o)                | yaw within 0.1 rad (+ slack) of π/2 for a rack in the workspace, else of 0  |
/// | poslimit(rack)            | xy within 0.01 m (+ slack) of (0.44, −0.33) or (0.82, 0.00)                 |
/// | tippable(o)               | always (it only relaxes on()'s upright test and lets the sampler tip o)    |
/// | inhand(o)                 | the gripper holds o                                                        |
/// | handlegrasp(hook)         | the hook is held on its handle, on the tail side (grasp x ≤ 0)              |
/// | upperhandlegrasp(hook)    | the hook is held on its handle, on the head side (grasp x ≥ 0)              |
///
/// Geometry. Every object is a union of oriented boxes in its frame: a box is one; the rack is its top slab,
/// four legs and two floor bars; the hook is its handle, its head and its joint, each as the box around its
/// cylinder or sphere; the table is its slab. Distances are exact distances between these
/// boxes (0 when they overlap). Footprints are the 2-D convex hulls of the whole object's bounding box
/// (box: its corners; hook: 0.40 × 0.22; rack: 0.22 × 0.32), projected on the table, as the reference's
/// shapely tests use them. "Upright" tests the object's z axis against world z (cos ≥ 0.99), as the
/// simulator does.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "stap_core/config.hpp"
#include "stap_core/geometry.hpp"
#include "stap_core/object_state.hpp"

namespace stap::sim {

/// A grounded predicate, e.g. {"on", {"red_box", "rack"}}.
struct Predicate {
  std::string name;
  std::vector<std::string> args;

  /// "on(red_box, rack)".
  std::string to_string() const;
  bool operator==(const Predicate& other) const { return name == other.name && args == other.args; }
  bool operator!=(const Predicate& other) const { return !(*this == other); }
};

/// Parses "name(arg, ...)" (whitespace around tokens is ignored; names are identifiers [A-Za-z0-9_]).
/// Only the syntax is checked here; see validate_predicate for the vocabulary.
/// @throws stap::InvalidArgumentError naming what is malformed.
Predicate parse_predicate(std::string_view text);

/// Which object kinds an argument accepts.
enum class ArgumentKinds {
  kAny,          ///< any object (the table included)
  kMovable,      ///< any object but the table
  kRack,         ///< a rack
  kHook,         ///< a hook
  kSupport,      ///< the table, a rack or a box (something with a top to stand on)
};

/// One entry of the predicate vocabulary.
struct PredicateInfo {
  std::string name;
  std::vector<ArgumentKinds> args;
  std::string doc;
};

/// Every predicate this evaluator knows, in the order the table above lists them.
const std::vector<PredicateInfo>& predicate_vocabulary();

/// The entry for `name`, or nullptr.
const PredicateInfo* find_predicate(std::string_view name);

/// Checks a predicate against the vocabulary: a known name, the right number of arguments, no argument
/// repeated, and argument kinds (`kind_of` gives an argument's kind, or std::nullopt for an unknown name).
/// Returns an empty string when valid, otherwise the reason ("unknown predicate 'onn' (known: ...)",
/// "on takes 2 arguments, got 1", "infront: 'hook' must be a rack, it is a hook", "unknown object 'x'").
template <class KindOf>
std::string validate_predicate(const Predicate& predicate, KindOf&& kind_of);

/// Tolerances of the evaluator. The defaults are the reference rules; the slacks absorb what settling does
/// to a pose sampled exactly inside a band (the rack drops 5 cm and may slide or turn a little).
struct PredicateOptions {
  double workspace_x_min = 0.40;
  double workspace_radius = 0.70;
  double operational_x_min = 0.50;
  double operational_x_max = 0.60;
  double obstruction_x_min = 0.575;
  double table_x_min = 0.28;
  /// "Above" tolerance (reference EPSILONS["aabb"], HEAD 0.05).
  double aabb_epsilon = 0.05;
  /// on(): largest gap between the child's bottom and the parent's top [m].
  double on_distance = 0.04;
  /// Upright: object z · world z ≥ this.
  double upright_cos = 0.99;
  /// aligned(): the reference clips the yaw noise at ±0.1 rad; this much more is accepted.
  double aligned_max_angle = 0.1;
  double aligned_slack = 0.05;
  /// poslimit(): the reference samples within ±0.01 m; this much more is accepted.
  double poslimit_eps = 0.01;
  double poslimit_slack = 0.01;
  /// handlegrasp/upperhandlegrasp: the grasp must lie within 0.01 m (reference MAX_GRASP_Y_OFFSET) plus this
  /// of the handle axis, and on the named side of the hook centre within this.
  double grasp_slack = 0.005;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("workspace_x_min", workspace_x_min, "workspace minimum x [m]", Range{-1.0, 1.0});
    a.field("workspace_radius", workspace_radius, "workspace radius [m]", Range{0.0, 2.0});
    a.field("operational_x_min", operational_x_min, "operational zone minimum x [m]", Range{-1.0, 1.0});
    a.field("operational_x_max", operational_x_max, "operational zone maximum x [m]", Range{-1.0, 1.0});
    a.field("obstruction_x_min", obstruction_x_min, "obstruction zone minimum x [m]", Range{-1.0, 1.0});
    a.field("table_x_min", table_x_min, "table region minimum x (OOD zone maximum) [m]", Range{-1.0, 1.0});
    a.field("aabb_epsilon", aabb_epsilon, "'above' tolerance [m]", Range{0.0, 0.5});
    a.field("on_distance", on_distance, "largest gap of on() [m]", Range{0.0, 0.5});
    a.field("upright_cos", upright_cos, "upright cosine", Range{0.0, 1.0});
    a.field("aligned_max_angle", aligned_max_angle, "aligned() yaw band [rad]", Range{0.0, 3.2});
    a.field("aligned_slack", aligned_slack, "aligned() settling slack [rad]", Range{0.0, 3.2});
    a.field("poslimit_eps", poslimit_eps, "poslimit() band [m]", Range{0.0, 1.0});
    a.field("poslimit_slack", poslimit_slack, "poslimit() settling slack [m]", Range{0.0, 1.0});
    a.field("grasp_slack", grasp_slack, "grasp-mode slack [m]", Range{0.0, 0.1});
  }
};

/// What the evaluator needs besides the objects.
struct PredicateContext {
  /// The whole initial state the predicate belongs to: free() and on() depend on other predicates of it
  /// (tippable, infront, beyondworkspace, inhand). May be null: then no other predicate is assumed.
  const std::vector<Predicate>* state = nullptr;
  /// Name of the object in the gripper (empty: nothing held) and its pose in the end-effector frame.
  std::string held_object;
  Pose grasp_transform;
  PredicateOptions options;
};

/// The evaluation of one predicate with the reason when it is false.
struct PredicateResult {
  bool value = false;
  /// Empty when true; otherwise what failed, e.g. "blue_box is 0.031 m from hook (min 0.05)".
  std::string reason;
  explicit operator bool() const { return value; }
};

/// Evaluates `predicate` on `objects`.
/// @throws stap::InvalidArgumentError for a predicate that fails validate_predicate (unknown name, arity,
///         unknown object, wrong argument kind).
PredicateResult evaluate(const Predicate& predicate, const std::vector<SceneObject>& objects,
                         const PredicateContext& context = {});

/// evaluate(...).value.
bool holds(const Predicate& predicate, const std::vector<SceneObject>& objects, const PredicateContext& context = {});

/// The predicates of `state` that are false, each with its reason (empty when all hold).
std::vector<std::pair<Predicate, std::string>> unsatisfied(const std::vector<Predicate>& state,
                                                           const std::vector<SceneObject>& objects,
                                                           const PredicateContext& context = {});

// ---- geometry used by the evaluator (exposed for tests and tools) ---------------------------------------

/// An oriented box: centre, rotation (columns = box axes in the world) and half extents.
struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

/// The boxes an object is made of, in the world frame (see the file comment).
std::vector<OrientedBox> object_boxes(const SceneObject& object);

/// The object's bounding box in its own frame (min, max corners): box ±size/2; hook ±(0.20, 0.11, 0.02);
/// rack x ±0.11, y ±0.16, z ∈ [−0.16, 0]; table ±(0.6, 0.45, 0.025).
std::pair<Eigen::Vector3d, Eigen::Vector3d> object_local_bounds(const SceneObject& object);

/// World-frame axis-aligned bounding box of the object's bounding box corners.
Eigen::AlignedBox3d world_aabb(const SceneObject& object);

/// Counter-clockwise 2-D convex hull of the object's bounding-box corners projected on the table.
std::vector<Eigen::Vector2d> footprint(const SceneObject& object);

/// Distance between two oriented boxes (0 when they overlap).
double box_distance(const OrientedBox& a, const OrientedBox& b);

/// Smallest distance between any box of `a` and any box of `b` (0 when they interpenetrate).
double object_distance(const SceneObject& a, const SceneObject& b);

/// True when two convex polygons (counter-clockwise) overlap or touch.
bool polygons_intersect(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b);

/// True when the segment p–q meets the convex polygon (crossing it or lying inside it).
bool segment_intersects_polygon(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                                const std::vector<Eigen::Vector2d>& polygon);

/// Yaw of the object's x axis in the table plane, (−π, π].
double object_yaw(const SceneObject& object);

/// True when the object's z axis is within acos(upright_cos) of world z.
bool is_upright(const SceneObject& object, double upright_cos = 0.99);

// ---- template implementation ------------------------------------------------------------------------------

namespace detail {
std::string validate_predicate_shape(const Predicate& predicate, const PredicateInfo** info);
std::string check_argument_kind(const PredicateInfo& info, std::size_t index, const std::string& arg,
                                std::optional<ObjectKind> kind);
}  // namespace detail

template <class KindOf>
std::string validate_predicate(const Predicate& predicate, KindOf&& kind_of) {
  const PredicateInfo* info = nullptr;
  std::string error = detail::validate_predicate_shape(predicate, &info);
  if (!error.empty()) return error;
  for (std::size_t i = 0; i < predicate.args.size(); ++i) {
    const std::optional<ObjectKind> kind = kind_of(predicate.args[i]);
    error = detail::check_argument_kind(*info, i, predicate.args[i], kind);
    if (!error.empty()) return error;
  }
  return {};
}

}  // namespace stap::sim
