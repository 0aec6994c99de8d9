#include "stap_sim/scene_generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include "stap_core/errors.hpp"
#include "stap_motion/inverse_kinematics.hpp"
#include "stap_sim/scene.hpp"

namespace stap::sim {
namespace {

using Rng = std::mt19937_64;

// ---- reference constants (stap_reference.md §1.2–1.3, table/utils.py, table/predicates.py) --------------
constexpr double kTableXMin = 0.28;          // table_x_min: generic table region starts here
constexpr double kTableYHalf = 0.45;
constexpr double kTableXMax = 0.9;           // far edge of the table
constexpr double kTableXNear = -0.3;         // near edge (behind the base)
constexpr double kWorkspaceXMin = 0.40;
constexpr double kWorkspaceRadius = 0.70;
constexpr double kOperationalXMin = 0.50;
constexpr double kOperationalXMax = 0.60;
constexpr double kObstructionXMin = 0.575;
constexpr double kHookZoneMarginScale = 0.25;  // TableBounds.MARGIN_SCALE[Hook]
constexpr double kAlignedStd = 0.05, kAlignedAbs = 0.1, kAlignedEps = 0.002;
constexpr double kPosLimitEps = 0.01;
const Eigen::Vector2d kRackInWorkspace(0.44, -0.33);
const Eigen::Vector2d kRackBeyondWorkspace(0.82, 0.0);
// Random start (reference §1.2 "Random robot start").
constexpr double kStartXMin = 0.28, kStartXMax = 0.7, kStartZ = 0.4;
// Inhand grasp sampler (reference Inhand.generate_grasp_pose).
constexpr double kMaxGraspYOffset = 0.01;
constexpr double kFingerCollisionMargin = 0.02;
constexpr double kFingerWidth = 0.022;
constexpr double kFingerHeight = 0.04;
constexpr double kFingerDistance = 0.08;
constexpr double kGraspThetaStd = 0.05;
constexpr double kPickThetaMin = -M_PI / 4, kPickThetaMax = 3 * M_PI / 4;

const std::set<std::string> kZones{"inworkspace",     "beyondworkspace", "inoperationalzone",
                                   "inobstructionzone", "incollisionzone", "inoodzone"};

double uniform(Rng& rng, double lo, double hi) {
  if (!(hi > lo)) return lo;
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
double between(Rng& rng, double a, double b) { return uniform(rng, std::min(a, b), std::max(a, b)); }
int uniform_int(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
double normal(Rng& rng, double stddev) { return std::normal_distribution<double>(0.0, stddev)(rng); }

struct Region {
  Eigen::Vector2d min, max;
  bool empty() const { return !(max.x() > min.x() && max.y() > min.y()); }
};

/// Half extents in xy of `o` turned by `yaw` about z (the margin of a region).
Eigen::Vector2d rotated_half_extents(const SceneObject& o, double yaw) {
  const LocalExtents e = local_extents(o);
  const Eigen::Vector2d half = 0.5 * (e.max - e.min).head<2>();
  const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
  return {c * half.x() + s * half.y(), s * half.x() + c * half.y()};
}

double local_bottom(const SceneObject& o) { return local_extents(o).min.z(); }

Eigen::AlignedBox3d aabb(const SceneObject& o) { return world_aabb(o); }

std::string reason_key(const Predicate& p) { return p.to_string(); }

/// One attempt's concrete scene: which object each present slot holds, the predicates that apply.
struct Instance {
  int variant = 0;
  std::vector<SceneObject> objects;               // present objects, scene order
  std::map<std::string, std::string> catalogue;   // slot → catalogue object
  std::vector<SkeletonAction> skeleton;
  std::vector<Predicate> state;
  std::string held;                               // inhand object ("" if none)

  int index(const std::string& name) const {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (objects[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }
  bool has(const std::string& name, const std::string& arg0) const {
    return std::any_of(state.begin(), state.end(),
                       [&](const Predicate& p) { return p.name == name && p.args[0] == arg0; });
  }
  const Predicate* find(const std::string& name, const std::string& arg0) const {
    for (const Predicate& p : state) {
      if (p.name == name && p.args[0] == arg0) return &p;
    }
    return nullptr;
  }
  const Predicate* zone(const std::string& arg0) const {
    for (const Predicate& p : state) {
      if (kZones.count(p.name) && p.args[0] == arg0) return &p;
    }
    return nullptr;
  }
};

/// A failed attempt: the key counted in the statistics and a human-readable detail.
struct Failure {
  std::vector<std::string> keys;
  std::string detail;
};

}  // namespace

// ---- stats ------------------------------------------------------------------------------------------------

void GenerationStats::merge(const GenerationStats& other) {
  attempts += other.attempts;
  rejections += other.rejections;
  seconds += other.seconds;
  for (const auto& [k, v] : other.reasons) reasons[k] += v;
}

RejectionCounts GenerationStats::by_predicate() const {
  RejectionCounts out;
  for (const auto& [key, count] : reasons) {
    const std::size_t open = key.find('(');
    out[open == std::string::npos ? key : key.substr(0, open)] += count;
  }
  return out;
}

void SceneGeneratorOptions::validate() const {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw InvalidArgumentError(std::string("SceneGeneratorOptions: ") + what);
  };
  require(max_attempts >= 1, "max_attempts must be >= 1");
  require(attempts_per_variant >= 1, "attempts_per_variant must be >= 1");
  require(pose_attempts >= 1, "pose_attempts must be >= 1");
  require(drop_height >= 0.0 && std::isfinite(drop_height), "drop_height must be >= 0");
  require(tipping_probability >= 0.0 && tipping_probability <= 1.0, "tipping_probability must be in [0, 1]");
  require(robot_start_attempts >= 1, "robot_start_attempts must be >= 1");
  require(settle_check_time >= 0.0 && std::isfinite(settle_check_time), "settle_check_time must be >= 0");
  require(settle_tolerance >= 0.0 && std::isfinite(settle_tolerance), "settle_tolerance must be >= 0");
  require(box_sizes == kBoxSizesHead || box_sizes == kBoxSizesPaper, "box_sizes must be 'head' or 'paper'");
}

PredicateContext predicate_context(const GeneratedScene& scene, const PredicateOptions& options) {
  PredicateContext c;
  c.state = &scene.initial_state;
  c.held_object = scene.snapshot.held_object;
  c.grasp_transform = scene.snapshot.grasp_transform;
  c.options = options;
  return c;
}

// ---- generator --------------------------------------------------------------------------------------------

struct SceneGenerator::Impl {
  TaskSpec task;
  SceneGeneratorOptions options;
  Simulator sim;
  std::vector<double> cumulative;  // variant probabilities

  Impl(TaskSpec t, SceneGeneratorOptions o, SimulationConfig c)
      : task(std::move(t)), options(std::move(o)), sim(std::move(c)) {
    options.validate();
    // A TaskSpec from parse_task_spec is valid; one built by hand must at least name its own slots.
    const auto kind_of = [this](const std::string& name) -> std::optional<ObjectKind> {
      const ObjectSlot* slot = task.find_slot(name);
      if (slot == nullptr) return std::nullopt;
      return slot->kind;
    };
    for (const TaskVariant& v : task.variants) {
      for (const Predicate& p : v.initial_state) {
        const std::string error = validate_predicate(p, kind_of);
        if (!error.empty()) throw InvalidArgumentError("task '" + task.name + "': " + p.to_string() + ": " + error);
      }
      for (const SkeletonAction& a : v.skeleton) {
        for (const std::string& arg : a.args) {
          if (!kind_of(arg)) throw InvalidArgumentError("task '" + task.name + "': " + a.to_string() + ": unknown object '" + arg + "'");
        }
      }
    }
    double total = 0.0;
    for (const TaskVariant& v : task.variants) cumulative.push_back(total += v.probability);
    if (task.variants.empty()) throw InvalidArgumentError("task '" + task.name + "' has no variants");
  }

  PredicateContext context(const Instance& in) const {
    PredicateContext c;
    c.state = &in.state;
    c.held_object = in.held;
    c.options = options.predicates;
    return c;
  }

  int draw_variant(Rng& rng) const {
    const double u = uniform(rng, 0.0, cumulative.back());
    for (std::size_t i = 0; i < cumulative.size(); ++i) {
      if (u < cumulative[i]) return static_cast<int>(i);
    }
    return static_cast<int>(cumulative.size()) - 1;
  }

  // Step 1: which objects are present (reference Variant / ObjectGroup reset).
  Instance instantiate(int variant_index, Rng& rng) const {
    const TaskVariant& v = task.variants[variant_index];
    const auto in_skeleton = [&](const std::string& name) {
      return std::any_of(v.skeleton.begin(), v.skeleton.end(), [&](const SkeletonAction& a) {
        return std::find(a.args.begin(), a.args.end(), name) != a.args.end();
      });
    };
    const auto in_state = [&](const std::string& name) {
      return std::any_of(v.initial_state.begin(), v.initial_state.end(), [&](const Predicate& p) {
        return std::find(p.args.begin(), p.args.end(), name) != p.args.end();
      });
    };
    std::map<std::string, std::optional<std::string>> choice;
    for (const ObjectGroup& g : task.groups) {
      std::vector<std::string> required, others;
      for (const ObjectSlot& s : task.objects) {
        if (s.group != g.name) continue;
        (in_skeleton(s.name) ? required : others).push_back(s.name);
      }
      const int slots = static_cast<int>(required.size() + others.size());
      const int members = static_cast<int>(g.members.size());
      const int hi = std::min(members, slots);
      const int lo = std::min(hi, std::max(static_cast<int>(required.size()), slots - g.nulls));
      const int count = uniform_int(rng, lo, hi);
      std::vector<std::string> pool = g.members;
      std::shuffle(pool.begin(), pool.end(), rng);
      std::size_t next = 0;
      for (const std::string& slot : required) choice[slot] = pool[next++];
      std::vector<std::optional<std::string>> rest;
      for (int i = static_cast<int>(required.size()); i < count; ++i) rest.emplace_back(pool[next++]);
      while (static_cast<int>(rest.size()) < static_cast<int>(others.size())) rest.emplace_back(std::nullopt);
      std::shuffle(rest.begin(), rest.end(), rng);
      for (std::size_t i = 0; i < others.size(); ++i) choice[others[i]] = rest[i];
    }
    for (const ObjectSlot& s : task.objects) {
      if (!s.group.empty()) continue;
      std::vector<std::string> real;
      int nulls = 0;
      for (const auto& c : s.variants) {
        if (c) real.push_back(*c); else ++nulls;
      }
      if (in_skeleton(s.name) || in_state(s.name) || nulls == 0) {
        choice[s.name] = real[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(real.size()) - 1))];
      } else {
        choice[s.name] = std::nullopt;
      }
    }
    Instance in;
    in.variant = variant_index;
    for (const ObjectSlot& s : task.objects) {
      const std::optional<std::string>& c = choice[s.name];
      if (!c) continue;
      SceneObject o = make_catalogue_object(*c, s.name, options.box_sizes);
      if (o.kind != ObjectKind::kTable) o.state.pose.position = Eigen::Vector3d(0.0, 0.0, -1.0);  // not placed yet
      in.objects.push_back(std::move(o));
      in.catalogue[s.name] = *c;
    }
    const auto present = [&](const std::string& name) { return in.catalogue.count(name) > 0; };
    for (const Predicate& p : v.initial_state) {
      if (std::all_of(p.args.begin(), p.args.end(), present)) in.state.push_back(p);
    }
    in.skeleton = v.skeleton;
    for (const Predicate& p : in.state) {
      if (p.name == "inhand") in.held = p.args[0];
    }
    return in;
  }

  double aligned_yaw(Rng& rng, double mean) const {
    double noise = 0.0;
    while (std::abs(noise) < kAlignedEps) noise = normal(rng, kAlignedStd);
    return wrap_angle(std::clamp(mean + noise, mean - kAlignedAbs, mean + kAlignedAbs));
  }

  // The table region of a zone predicate for an object turned by `yaw` (reference *.get_bounds_and_margin).
  Region table_region(const std::string& zone, const SceneObject& o, double yaw) const {
    Eigen::Vector2d margin = rotated_half_extents(o, yaw);
    Region r{{kTableXMin, -kTableYHalf}, {kTableXMax, kTableYHalf}};
    if (zone == "inworkspace") {
      r.min.x() = kWorkspaceXMin;
      r.max.x() = kWorkspaceRadius;
    } else if (zone == "beyondworkspace") {
      r.min.x() = kWorkspaceRadius * std::cos(std::asin(kTableYHalf / kWorkspaceRadius));
    } else if (zone == "inoperationalzone" || zone == "inobstructionzone" || zone == "incollisionzone") {
      if (o.kind == ObjectKind::kHook) margin *= kHookZoneMarginScale;
      r.min.x() = zone == "inoperationalzone" ? kOperationalXMin : zone == "inobstructionzone" ? kObstructionXMin : kWorkspaceXMin;
      r.max.x() = zone == "inoperationalzone" ? kOperationalXMax : zone == "inobstructionzone" ? kWorkspaceRadius : kOperationalXMin;
    } else if (zone == "inoodzone") {
      r.min.x() = kTableXNear;
      r.max.x() = kTableXMin;
    }
    r.min += margin;
    r.max -= margin;
    return r;
  }

  // Reference On.compute_stable_region: a region of the parent's top face in the parent frame.
  static Region stable_region(const SceneObject& child, double child_yaw, const SceneObject& parent) {
    const Eigen::Vector2d margin = rotated_half_extents(child, child_yaw - yaw_of(parent.state.pose.orientation));
    const LocalExtents pe = local_extents(parent);
    const Eigen::Vector2d size = (pe.max - pe.min).head<2>();
    Region r{margin, size - margin};
    if (r.empty()) {
      const Eigen::Vector2d ratio = 2.0 * margin.cwiseQuotient(size);
      const auto lo = [](double v) { return std::min(0.25 * v, 0.45); };
      const auto hi = [](double v) { return std::max(0.55, std::min(0.75 * v, 0.95)); };
      r.min = size.cwiseProduct(Eigen::Vector2d(lo(ratio.x()), lo(ratio.y())));
      r.max = size.cwiseProduct(Eigen::Vector2d(hi(ratio.x()), hi(ratio.y())));
    }
    r.min -= 0.5 * size;
    r.max -= 0.5 * size;
    return r;
  }

  // Step 2 for one on(child, parent). Returns false with `failure` filled.
  bool place(Instance& in, const Predicate& on, std::vector<bool>& placed, Rng& rng, Failure* failure) const {
    const int ci = in.index(on.args[0]);
    const int pi = in.index(on.args[1]);
    SceneObject& child = in.objects[ci];
    const SceneObject& parent = in.objects[pi];
    const Predicate* zone = in.zone(child.name);
    const bool aligned = in.has("aligned", child.name);
    const bool rack = child.kind == ObjectKind::kRack;

    double yaw = 0.0;
    double ceiling = std::numeric_limits<double>::infinity();  // highest the child's top may start
    bool in_parent_frame = false;  // region in the frame of `frame_object`
    const SceneObject* frame_object = &parent;
    Region region;
    std::string region_predicate = on.to_string();
    if (parent.kind == ObjectKind::kTable) {
      const Predicate* under_rack = nullptr;
      for (const Predicate& p : in.state) {
        if (p.name == "under" && p.args[0] == child.name) under_rack = &p;
      }
      if (in.has("poslimit", child.name) && rack) {
        std::string z = zone ? zone->name : (uniform_int(rng, 0, 1) == 0 ? "inworkspace" : "beyondworkspace");
        if (z != "inworkspace" && z != "beyondworkspace") {
          failure->keys = {"no_region(" + zone->to_string() + ")"};
          failure->detail = "poslimit(" + child.name + ") has positions only in and beyond the workspace";
          return false;
        }
        const Eigen::Vector2d centre = z == "inworkspace" ? kRackInWorkspace : kRackBeyondWorkspace;
        yaw = aligned ? aligned_yaw(rng, z == "inworkspace" ? 0.5 * M_PI : 0.0) : uniform(rng, -M_PI, M_PI);
        region = {centre - Eigen::Vector2d::Constant(kPosLimitEps), centre + Eigen::Vector2d::Constant(kPosLimitEps)};
      } else if (under_rack != nullptr) {
        // Reference On.sample: under(child, rack) samples the rack's stable region, at table height.
        const int ri = in.index(under_rack->args[1]);
        if (ri < 0 || !placed[ri]) {
          failure->keys = {"no_region(" + under_rack->to_string() + ")"};
          failure->detail = "the rack is not placed before " + child.name;
          return false;
        }
        frame_object = &in.objects[ri];
        // Dropped below the rack's top slab, not into it (the reference leaves that overlap to the physics).
        ceiling = aabb(*frame_object).max().z() - kRackThickness - 0.001;
        yaw = aligned ? aligned_yaw(rng, 0.0) : uniform(rng, -M_PI, M_PI);
        region = stable_region(child, yaw, *frame_object);
        in_parent_frame = true;
        region_predicate = under_rack->to_string();
      } else {
        double mean = 0.0;
        if (rack && zone && zone->name == "inworkspace") mean = 0.5 * M_PI;
        yaw = aligned ? aligned_yaw(rng, mean) : uniform(rng, -M_PI, M_PI);
        region = table_region(zone ? zone->name : std::string(), child, yaw);
        if (zone) region_predicate = zone->to_string();
        for (const Predicate& p : in.state) {
          if (p.name != "infront" || p.args[0] != child.name) continue;
          const int ri = in.index(p.args[1]);
          if (ri < 0 || !placed[ri]) {
            failure->keys = {"no_region(" + p.to_string() + ")"};
            failure->detail = "the rack is not placed before " + child.name;
            return false;
          }
          const Eigen::AlignedBox3d box = aabb(in.objects[ri]);
          const Eigen::Vector2d margin = rotated_half_extents(child, yaw);
          const Region front{Eigen::Vector2d(kWorkspaceXMin, box.min().y()) + margin,
                             Eigen::Vector2d(box.min().x(), box.max().y()) - margin};
          region.min = region.min.cwiseMax(front.min);
          region.max = region.max.cwiseMin(front.max);
          region_predicate = p.to_string();
          // Reference On.compute_bound_intersection: the only region whose emptiness fails the draw.
          if (region.empty()) {
            failure->keys = {"no_region(" + region_predicate + ")"};
            failure->detail = "the zone and " + region_predicate + " do not intersect";
            return false;
          }
        }
      }
    } else {
      yaw = aligned ? aligned_yaw(rng, 0.0) : uniform(rng, -M_PI, M_PI);
      region = stable_region(child, yaw, parent);
      in_parent_frame = true;
    }

    // Predicates checked on each pose (reference: Free and TableBounds of the child).
    std::vector<Predicate> checks;
    for (const Predicate& p : in.state) {
      if ((p.name == "free" || kZones.count(p.name)) && p.args[0] == child.name) checks.push_back(p);
    }
    std::vector<SceneObject> world;  // the placed objects plus the child (last)
    for (std::size_t i = 0; i < in.objects.size(); ++i) {
      if (placed[i]) world.push_back(in.objects[i]);
    }
    world.push_back(child);
    const PredicateContext ctx = context(in);
    // Without settling there is nothing to fall: objects are put on their supports directly.
    const LocalExtents child_extents = local_extents(child);
    const double support = aabb(parent).max().z();
    const double top = std::max(support, std::min(support + (options.settle ? options.drop_height : 0.0),
                                                  ceiling - (child_extents.max.z() - child_extents.min.z())));
    const bool tippable = in.has("tippable", child.name) && child.kind == ObjectKind::kBox;

    for (int attempt = 0; attempt < options.pose_attempts; ++attempt) {
      // A region narrower than the object has min > max; like numpy.random.uniform, draw between the two.
      const Eigen::Vector2d xy(between(rng, region.min.x(), region.max.x()), between(rng, region.min.y(), region.max.y()));
      Pose pose;
      if (in_parent_frame) {
        const Pose& fp = frame_object->state.pose;
        pose.position = fp.position + fp.orientation * Eigen::Vector3d(xy.x(), xy.y(), 0.0);
      } else {
        pose.position = Eigen::Vector3d(xy.x(), xy.y(), 0.0);
      }
      pose.orientation = yaw_quaternion(yaw);
      pose.position.z() = top - local_bottom(child);
      if (tippable && uniform(rng, 0.0, 1.0) < options.tipping_probability) {
        Eigen::Vector2d axis(uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0));
        if (axis.norm() < 1e-9) axis = Eigen::Vector2d::UnitX();
        axis.normalize();
        pose.orientation = (pose.orientation * Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d(axis.x(), axis.y(), 0.0)))
                               .normalized();
        const Eigen::Vector3d size = child.state.box_size;
        pose.position.z() = top + 0.8 * std::max(size.x(), size.y());
      }
      world.back().state.pose = pose;
      bool ok = true;
      for (const Predicate& p : checks) {
        const PredicateResult r = evaluate(p, world, ctx);
        if (!r.value) {
          failure->keys = {reason_key(p)};
          failure->detail = r.reason;
          ok = false;
          break;
        }
      }
      if (!ok) continue;
      for (std::size_t i = 0; ok && i + 1 < world.size(); ++i) {
        if (world[i].kind == ObjectKind::kTable) continue;
        if (object_distance(world[i], world.back()) <= 0.0) {
          failure->keys = {"overlap(" + child.name + ")"};
          failure->detail = child.name + " interpenetrates " + world[i].name + " at every pose tried";
          ok = false;
        }
      }
      if (!ok) continue;
      child.state.pose = pose;
      placed[ci] = true;
      return true;
    }
    return false;
  }

  // Step 3: a grasp in the object frame, reference Inhand.generate_grasp_pose. Returns the end-effector
  // pose in the object frame (top-down, yawed by θ relative to the object) and the finger opening.
  std::pair<Eigen::Isometry3d, double> sample_grasp(const SceneObject& o, const Instance& in, Rng& rng) const {
    const LocalExtents e = local_extents(o);
    Eigen::Vector3d lo = e.min, hi = e.max;
    double theta = 0.0;
    double opening = 0.0;
    if (o.kind == ObjectKind::kHook) {
      const double r = kHookRadius;
      const double handle = o.state.handle_length > 0 ? o.state.handle_length : kHookHandleLength;
      const double head = o.state.head_length > 0 ? o.state.head_length : kHookHeadLength;
      const double sign = o.state.handle_y > 0 ? 1.0 : -1.0;
      const double handle_y = sign * ((head + r) / 2 - r);
      const double head_x = -(handle + r) / 2 + handle;
      const bool handle_grasp = in.has("handlegrasp", o.name);
      const bool upper = in.has("upperhandlegrasp", o.name);
      if (handle_grasp || upper || uniform(rng, 0.0, 1.0) < handle / (handle + head)) {
        if (upper) lo.x() = 0.0;
        lo.y() = handle_y - kMaxGraspYOffset;
        lo.z() += kFingerCollisionMargin;
        hi.x() = handle_grasp ? 0.0 : head_x - r - 0.5 * kFingerWidth;
        hi.y() = handle_y + kMaxGraspYOffset;
        theta = 0.0;
      } else {
        lo.x() = head_x - kMaxGraspYOffset;
        hi.x() = head_x + kMaxGraspYOffset;
        if (sign < 0) lo.y() = handle_y + r + 0.5 * kFingerWidth;
        else hi.y() = handle_y - r - 0.5 * kFingerWidth;
        lo.z() += kFingerCollisionMargin;
        theta = 0.5 * M_PI;
      }
      opening = 2 * r;
    } else {
      theta = uniform_int(rng, 0, 1) == 0 ? 0.0 : 0.5 * M_PI;
      const int across = theta == 0.0 ? 1 : 0;  // the axis the pads close along
      const double centre = 0.5 * (lo[across] + hi[across]);
      lo[across] = std::max(lo[across] + 0.5 * kFingerDistance, centre - kMaxGraspYOffset);
      hi[across] = std::min(hi[across] - 0.5 * kFingerDistance, centre + kMaxGraspYOffset);
      // (lo > hi for boxes narrower than the finger distance: the draw is then between the two, as numpy does.)
      lo.z() += kFingerCollisionMargin;
      lo.z() = std::max(lo.z(), hi.x() - kFingerHeight);
    }
    Eigen::Vector3d xyz;
    for (int i = 0; i < 3; ++i) xyz[i] = uniform(rng, std::min(lo[i], hi[i]), std::max(lo[i], hi[i]));
    theta = std::clamp(theta + normal(rng, kGraspThetaStd), kPickThetaMin, kPickThetaMax);
    Eigen::Isometry3d ee_in_object = Eigen::Isometry3d::Identity();
    ee_in_object.translation() = xyz;
    ee_in_object.linear() = top_down_quaternion(theta).toRotationMatrix();
    if (o.kind == ObjectKind::kBox) {
      // Width of the box across the pads (the end effector's y axis).
      const Eigen::Vector3d pads = ee_in_object.linear().col(1);
      opening = std::abs(pads.x()) * o.state.box_size.x() + std::abs(pads.y()) * o.state.box_size.y();
    }
    return {ee_in_object, opening};
  }

  // Step 4: arm joints for a random top-down start (or home).
  motion::JointVector robot_start(Rng& rng) const {
    const motion::PandaModel& model = sim.model();
    const motion::JointVector home = motion::PandaModel::home();
    if (!options.random_robot_start) return home;
    for (int attempt = 0; attempt < options.robot_start_attempts; ++attempt) {
      double x = 0.0, y = 0.0;
      do {
        x = uniform(rng, kStartXMin, kStartXMax);
        y = uniform(rng, -kTableYHalf, kTableYHalf);
      } while (std::hypot(x, y) >= kWorkspaceRadius);
      const double yaw = uniform(rng, -M_PI, M_PI);
      motion::IkOptions ik;
      ik.seed = rng();
      // The pads are symmetric: try the yaw nearer the heading first (panda IK note, inverse_kinematics.hpp).
      const double heading = std::atan2(y, x);
      const double first = std::abs(wrap_angle(yaw - heading)) <= 0.5 * M_PI ? yaw : wrap_angle(yaw + M_PI);
      for (double candidate : {first, wrap_angle(first + M_PI)}) {
        Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
        target.translation() = Eigen::Vector3d(x, y, kStartZ);
        target.linear() = top_down_quaternion(candidate).toRotationMatrix();
        const motion::IkResult r = motion::solve_ik(model, target, home, ik);
        if (r.ok()) return r.joints;
      }
    }
    return home;
  }

  // Steps 3–4: the snapshot to settle.
  WorldSnapshot start_state(Instance& in, Rng& rng) const {
    WorldSnapshot s;
    const motion::JointVector q = robot_start(rng);
    for (int i = 0; i < 7; ++i) s.arm_joints[i] = q[i];
    const Eigen::Isometry3d ee = sim.model().end_effector_pose(q);
    s.end_effector = Pose::from_isometry(ee);
    s.gripper_opening = kGripperOpenOpening;
    if (!in.held.empty()) {
      SceneObject& o = in.objects[in.index(in.held)];
      const auto [ee_in_object, opening] = sample_grasp(o, in, rng);
      const Eigen::Isometry3d object_in_ee = ee_in_object.inverse();
      s.held_object = o.name;
      s.grasp_transform = Pose::from_isometry(object_in_ee);
      o.state.pose = Pose::from_isometry(ee * object_in_ee);
      const motion::GripperGeometry& g = sim.model().gripper();
      s.gripper_opening = std::clamp(opening, g.min_opening(), g.max_opening());
    }
    s.objects = in.objects;
    return s;
  }

  // One attempt. Returns the settled snapshot, or nullopt with `failure` filled.
  std::optional<WorldSnapshot> attempt(Instance& in, std::uint64_t seed, Rng& rng, Failure* failure) {
    std::vector<bool> placed(in.objects.size(), false);
    for (std::size_t i = 0; i < in.objects.size(); ++i) placed[i] = in.objects[i].kind == ObjectKind::kTable;
    // Parents before children, otherwise in the order listed.
    std::vector<const Predicate*> pending;
    for (const Predicate& p : in.state) {
      if (p.name == "on") pending.push_back(&p);
    }
    while (!pending.empty()) {
      auto it = std::find_if(pending.begin(), pending.end(), [&](const Predicate* p) { return placed[in.index(p->args[1])]; });
      if (it == pending.end()) {
        failure->keys = {"no_region(" + pending.front()->to_string() + ")"};
        failure->detail = "the support of " + pending.front()->to_string() + " is never placed";
        return std::nullopt;
      }
      if (!place(in, **it, placed, rng, failure)) return std::nullopt;
      pending.erase(it);
    }
    WorldSnapshot start = start_state(in, rng);
    if (!options.settle) return check(in, start, failure) ? std::optional<WorldSnapshot>(start) : std::nullopt;

    sim.set_seed(seed);
    sim.restore(start);
    sim.settle(sim.config().reset_settle_timeout);
    const WorldSnapshot settled = sim.snapshot();
    if (options.settle_check_time > 0.0) {
      sim.settle(options.settle_check_time);
      const WorldSnapshot later = sim.snapshot();
      for (std::size_t i = 0; i < later.objects.size(); ++i) {
        const Pose& a = settled.objects[i].state.pose;
        const Pose& b = later.objects[i].state.pose;
        if ((a.position - b.position).norm() > options.settle_tolerance ||
            rotation_angle_between(a.orientation, b.orientation) > 10.0 * options.settle_tolerance) {
          failure->keys = {"not_at_rest"};
          failure->detail = later.objects[i].name + " is still moving after " +
                            std::to_string(sim.config().reset_settle_timeout) + " s";
          return std::nullopt;
        }
      }
      if (!check(in, later, failure)) return std::nullopt;
      return later;
    }
    if (!check(in, settled, failure)) return std::nullopt;
    return settled;
  }

  // Step 5's checks on a (settled) state.
  bool check(const Instance& in, const WorldSnapshot& s, Failure* failure) const {
    for (const SceneObject& o : s.objects) {
      if (o.kind != ObjectKind::kTable && o.state.pose.position.z() < 0.0) {
        failure->keys = {"below_table"};
        failure->detail = o.name + " fell below the table top";
        return false;
      }
    }
    if (s.held_object != in.held) {
      failure->keys = {"dropped(" + in.held + ")"};
      failure->detail = "the gripper lost " + in.held;
      return false;
    }
    for (const Predicate& p : in.state) {
      if (p.name != "on" || p.args[1] == "table") continue;
      const SceneObject* child = s.find_object(p.args[0]);
      const SceneObject* parent = s.find_object(p.args[1]);
      if (parent->kind == ObjectKind::kTable) continue;
      if (!(aabb(*child).min().z() > aabb(*parent).max().z() - options.predicates.aabb_epsilon)) {
        failure->keys = {"fell_off(" + p.args[0] + ", " + p.args[1] + ")"};
        failure->detail = p.args[0] + " fell off " + p.args[1];
        return false;
      }
    }
    PredicateContext ctx = context(in);
    ctx.grasp_transform = s.grasp_transform;
    const auto bad = unsatisfied(in.state, s.objects, ctx);
    if (!bad.empty()) {
      failure->keys.clear();
      for (const auto& [p, why] : bad) failure->keys.push_back(reason_key(p));
      failure->detail = bad.front().first.to_string() + ": " + bad.front().second;
      return false;
    }
    return true;
  }

  GeneratedScene generate(std::uint64_t seed) {
    const auto start_time = std::chrono::steady_clock::now();
    Rng rng(seed);
    GenerationStats stats;
    std::map<std::string, std::string> details;
    int variant = 0;
    for (int a = 0; a < options.max_attempts; ++a) {
      if (a % options.attempts_per_variant == 0) variant = draw_variant(rng);
      Instance in = instantiate(variant, rng);
      Failure failure;
      ++stats.attempts;
      std::optional<WorldSnapshot> result = attempt(in, seed, rng, &failure);
      if (result) {
        GeneratedScene scene;
        scene.task = task.name;
        scene.variant = in.variant;
        scene.objects = result->objects;
        scene.snapshot = std::move(*result);
        scene.skeleton = in.skeleton;
        scene.initial_state = in.state;
        scene.catalogue = in.catalogue;
        scene.seed = seed;
        scene.attempts = a + 1;
        stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
        scene.stats = stats;
        return scene;
      }
      ++stats.rejections;
      for (const std::string& k : failure.keys) {
        ++stats.reasons[k];
        details[k] = failure.detail;
      }
    }
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    std::vector<std::pair<std::string, long>> ranked(stats.reasons.begin(), stats.reasons.end());
    std::sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.second > y.second; });
    std::ostringstream message;
    message << "task '" << task.name << "', seed " << seed << ": no scene satisfies the initial state after "
            << stats.attempts << " attempts; unsatisfied:";
    for (std::size_t i = 0; i < ranked.size() && i < 5; ++i) {
      message << (i ? ";" : "") << " " << ranked[i].first << " in " << ranked[i].second << " attempts (last: "
              << details[ranked[i].first] << ")";
    }
    throw SceneGenerationError(message.str(), std::move(stats));
  }
};

SceneGenerator::SceneGenerator(TaskSpec task, SceneGeneratorOptions options, SimulationConfig sim)
    : impl_(std::make_unique<Impl>(std::move(task), std::move(options), std::move(sim))) {}
SceneGenerator::~SceneGenerator() = default;
SceneGenerator::SceneGenerator(SceneGenerator&&) noexcept = default;
SceneGenerator& SceneGenerator::operator=(SceneGenerator&&) noexcept = default;

const TaskSpec& SceneGenerator::task() const { return impl_->task; }
const SceneGeneratorOptions& SceneGenerator::options() const { return impl_->options; }
GeneratedScene SceneGenerator::generate(std::uint64_t seed) { return impl_->generate(seed); }
Simulator& SceneGenerator::simulator() { return impl_->sim; }

}  // namespace stap::sim
