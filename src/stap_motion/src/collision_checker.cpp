#include "stap_motion/collision_checker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "ode_support.hpp"
#include "stap_core/errors.hpp"
#include "stap_motion/distance.hpp"

namespace stap::motion {
namespace {

enum class Group : std::uint8_t { kArm, kPad, kAttached };

struct RobotPart {
  LinkGeometry shape;  // offset in the frame of `shape.link` (kWorld for the base)
  Group group = Group::kArm;
  dGeomID geom = nullptr;
};

struct ScenePart {
  LinkGeometry shape;  // offset in the object frame
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();
  int object = -1;
  dGeomID geom = nullptr;
};

// Geom data: robot part i ↦ i + 1, scene part j ↦ −(j + 1).
void* tag(std::intptr_t value) { return reinterpret_cast<void*>(value); }
std::intptr_t tag_of(dGeomID geom) { return reinterpret_cast<std::intptr_t>(dGeomGetData(geom)); }

bool finite_pose(const Pose& pose) {
  return pose.position.allFinite() && pose.orientation.coeffs().allFinite() &&
         std::abs(pose.orientation.norm() - 1.0) < 1e-6;
}

bool finite_isometry(const Eigen::Isometry3d& t) { return t.matrix().allFinite(); }

}  // namespace

struct CollisionChecker::Impl {
  PandaModel model;
  CollisionCheckerOptions options;
  std::vector<SceneObject> scene;
  std::optional<AttachedObject> attached;

  dSpaceID robot_space = nullptr;
  dSpaceID scene_space = nullptr;
  std::vector<RobotPart> robot;
  std::vector<ScenePart> scene_parts;
  // self_checked[i * robot.size() + j]: whether pair (i, j) counts as a self-collision.
  std::vector<char> self_checked;
  JointVector lever = JointVector::Zero();
  std::int64_t checks = 0;

  // Callback scratch.
  bool found = false;
  CollisionReport* report = nullptr;

  Impl(const PandaModel& m, std::vector<SceneObject> objects, CollisionCheckerOptions o)
      : model(m), options(std::move(o)), scene(std::move(objects)) {
    detail::init_ode();
    validate();
    try {
      rebuild();
    } catch (...) {
      destroy();  // a throwing constructor runs no destructor: the ODE spaces built so far would leak
      throw;
    }
  }

  ~Impl() { destroy(); }

  void validate() const {
    if (!(options.margin >= 0.0) || !std::isfinite(options.margin)) {
      throw InvalidArgumentError("CollisionChecker: margin must be a finite value >= 0");
    }
    if (!std::isfinite(options.gripper_opening)) {
      throw InvalidArgumentError("CollisionChecker: gripper_opening is not finite");
    }
    for (const SceneObject& o : scene) {
      if (!finite_pose(o.state.pose)) {
        throw InvalidArgumentError("CollisionChecker: object '" + o.name + "' has a non-finite or non-unit pose");
      }
    }
    for (const std::string& name : options.ignored_objects) {
      const bool known = std::any_of(scene.begin(), scene.end(), [&](const SceneObject& o) { return o.name == name; });
      if (!known) throw InvalidArgumentError("CollisionChecker: ignored object '" + name + "' is not in the scene");
    }
  }

  void destroy() {
    // Spaces destroy the geoms they contain.
    if (robot_space != nullptr) dSpaceDestroy(robot_space);
    if (scene_space != nullptr) dSpaceDestroy(scene_space);
    robot_space = scene_space = nullptr;
    robot.clear();
    scene_parts.clear();
  }

  Eigen::Isometry3d end_effector_in_hand() const { return model.gripper().base_in_end_effector().inverse(); }

  void rebuild() {
    destroy();
    robot_space = dSimpleSpaceCreate(nullptr);
    scene_space = dSimpleSpaceCreate(nullptr);
    dSpaceSetCleanup(robot_space, 1);
    dSpaceSetCleanup(scene_space, 1);
    const double margin = options.margin;

    for (const LinkGeometry& g : model.collision_geometry()) robot.push_back({g, Group::kArm});
    const GripperGeometry& gripper = model.gripper();
    const Eigen::Isometry3d ee_in_hand = end_effector_in_hand();
    const auto pads = gripper.pad_poses_in_end_effector(options.gripper_opening);
    for (int p = 0; p < 2; ++p) {
      LinkGeometry pad = box_at(kHandFrame, Eigen::Vector3d::Zero(), gripper.pad_size, p == 0 ? "left pad" : "right pad");
      pad.offset = ee_in_hand * pads[p];
      robot.push_back({pad, Group::kPad});
    }
    if (attached) {
      for (LinkGeometry part : object_geometry(attached->object)) {
        part.link = kHandFrame;
        part.offset = ee_in_hand * attached->object_in_end_effector * part.offset;
        robot.push_back({part, Group::kAttached});
      }
    }
    for (std::size_t i = 0; i < robot.size(); ++i) {
      RobotPart& part = robot[i];
      part.geom = detail::create_geom(part.shape, margin);
      dGeomSetData(part.geom, tag(static_cast<std::intptr_t>(i) + 1));
      dSpaceAdd(robot_space, part.geom);
      if (part.shape.link == LinkGeometry::kWorld) detail::set_geom_pose(part.geom, part.shape.offset);
    }

    for (std::size_t k = 0; k < scene.size(); ++k) {
      const SceneObject& object = scene[k];
      if (attached && attached->object.name == object.name) continue;
      if (std::find(options.ignored_objects.begin(), options.ignored_objects.end(), object.name) !=
          options.ignored_objects.end()) {
        continue;
      }
      const Eigen::Isometry3d pose = object.state.pose.isometry();
      for (const LinkGeometry& part : object_geometry(object)) {
        ScenePart sp{part, pose, static_cast<int>(k)};
        sp.geom = detail::create_geom(part, 0.0);
        dGeomSetData(sp.geom, tag(-static_cast<std::intptr_t>(scene_parts.size()) - 1));
        detail::set_geom_pose(sp.geom, pose * part.offset);
        dSpaceAdd(scene_space, sp.geom);
        scene_parts.push_back(sp);
      }
    }
    compute_self_pairs();
    compute_lever_arms();
  }

  void compute_self_pairs() {
    const std::size_t n = robot.size();
    self_checked.assign(n * n, 0);
    const auto home = model.link_poses(PandaModel::home());
    const auto frame_pose = [&](int link) {
      return link == LinkGeometry::kWorld ? Eigen::Isometry3d::Identity() : home[link];
    };
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const RobotPart& a = robot[i];
        const RobotPart& b = robot[j];
        bool checked = std::abs(a.shape.link - b.shape.link) > 1;
        if (a.group == Group::kAttached && b.group == Group::kAttached) checked = false;
        const bool one_attached = (a.group == Group::kAttached) != (b.group == Group::kAttached);
        if (one_attached) {
          // The carried object rides in the hand: only the arm proper (frames below the hand) can hit it.
          const RobotPart& other = a.group == Group::kAttached ? b : a;
          checked = other.shape.link != kHandFrame;
        } else if (checked) {
          // Default collisions: parts already touching at home never count.
          const double d =
              stap::motion::signed_distance(a.shape, frame_pose(a.shape.link), b.shape, frame_pose(b.shape.link)).distance;
          if (d <= 0.0) checked = false;
        }
        self_checked[i * n + j] = self_checked[j * n + i] = checked ? 1 : 0;
      }
    }
  }

  void compute_lever_arms() {
    // Distances between consecutive frame origins are constant (joint j turns about the z axis through the
    // origin of frame j, and the next origin is fixed in frame j), so any configuration gives them.
    const auto poses = model.link_poses(PandaModel::home());
    double chain[kNumLinkFrames] = {0};
    for (int k = 1; k < kNumLinkFrames; ++k) chain[k] = (poses[k].translation() - poses[k - 1].translation()).norm();
    for (int j = 0; j < 7; ++j) {
      double r = 0.0;
      for (const RobotPart& part : robot) {
        const int frame = part.shape.link;
        if (frame < j) continue;  // the base (kWorld) and frames before joint j do not move with it
        double reach = part.shape.offset.translation().norm() + bounding_radius(part.shape);
        for (int k = j + 1; k <= frame; ++k) reach += chain[k];
        r = std::max(r, reach);
      }
      lever[j] = r;
    }
  }

  void place(const JointVector& q) {
    const auto poses = model.link_poses(q);
    for (const RobotPart& part : robot) {
      if (part.shape.link == LinkGeometry::kWorld) continue;
      detail::set_geom_pose(part.geom, poses[part.shape.link] * part.shape.offset);
    }
  }

  void record(int robot_index, const std::string& other, bool self, double depth) {
    found = true;
    if (report == nullptr) return;
    report->collision = true;
    report->robot_part = robot[robot_index].shape.name;
    report->object = other;
    report->self_collision = self;
    report->depth = depth;
  }

  static void environment_callback(void* data, dGeomID g1, dGeomID g2) {
    auto* self = static_cast<Impl*>(data);
    if (self->found) return;
    const std::intptr_t t1 = tag_of(g1);
    const std::intptr_t t2 = tag_of(g2);
    const int r = static_cast<int>((t1 > 0 ? t1 : t2) - 1);
    const int s = static_cast<int>(-(t1 > 0 ? t2 : t1) - 1);
    if (self->robot[r].shape.link == LinkGeometry::kWorld) return;  // the base stands on the table
    dContactGeom contact;
    if (dCollide(g1, g2, 1, &contact, sizeof(dContactGeom)) > 0) {
      const ScenePart& part = self->scene_parts[s];
      self->record(r, self->scene[part.object].name, false, contact.depth);
    }
  }

  static void self_callback(void* data, dGeomID g1, dGeomID g2) {
    auto* self = static_cast<Impl*>(data);
    if (self->found) return;
    const int i = static_cast<int>(tag_of(g1) - 1);
    const int j = static_cast<int>(tag_of(g2) - 1);
    if (!self->self_checked[static_cast<std::size_t>(i) * self->robot.size() + j]) return;
    dContactGeom contact;
    if (dCollide(g1, g2, 1, &contact, sizeof(dContactGeom)) > 0 &&
        contact.depth > 2.0 * self->options.margin + 1e-9) {
      self->record(i, self->robot[j].shape.name, true, contact.depth - 2.0 * self->options.margin);
    }
  }

  bool run(const JointVector& q, CollisionReport* out) {
    ++checks;
    place(q);
    found = false;
    report = out;
    dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space), reinterpret_cast<dGeomID>(scene_space), this,
                   &Impl::environment_callback);
    if (!found && options.self_collision) dSpaceCollide(robot_space, this, &Impl::self_callback);
    report = nullptr;
    return found;
  }
};

CollisionChecker::CollisionChecker(const PandaModel& model, std::vector<SceneObject> scene,
                                   CollisionCheckerOptions options)
    : impl_(std::make_unique<Impl>(model, std::move(scene), std::move(options))) {}

CollisionChecker::~CollisionChecker() = default;
CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;

const PandaModel& CollisionChecker::model() const { return impl_->model; }
const CollisionCheckerOptions& CollisionChecker::options() const { return impl_->options; }
const std::vector<SceneObject>& CollisionChecker::scene() const { return impl_->scene; }
const std::optional<AttachedObject>& CollisionChecker::attached() const { return impl_->attached; }
const JointVector& CollisionChecker::lever_arms() const { return impl_->lever; }
std::int64_t CollisionChecker::checks() const { return impl_->checks; }

void CollisionChecker::attach(const AttachedObject& object) {
  if (!finite_isometry(object.object_in_end_effector)) {
    throw InvalidArgumentError("CollisionChecker::attach: the grasp transform of '" + object.object.name +
                               "' is not finite");
  }
  object_geometry(object.object);  // validates the shape
  impl_->attached = object;
  impl_->rebuild();
}

void CollisionChecker::detach() {
  if (!impl_->attached) return;
  impl_->attached.reset();
  impl_->rebuild();
}

void CollisionChecker::set_margin(double margin) {
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    throw InvalidArgumentError("CollisionChecker: margin must be a finite value >= 0");
  }
  if (margin == impl_->options.margin) return;
  impl_->options.margin = margin;
  impl_->rebuild();
}

bool CollisionChecker::in_collision(const JointVector& joints) { return impl_->run(joints, nullptr); }

CollisionReport CollisionChecker::check(const JointVector& joints) {
  CollisionReport report;
  impl_->run(joints, &report);
  return report;
}

ClearanceReport CollisionChecker::signed_distance(const JointVector& joints) {
  const Impl& impl = *impl_;
  const auto poses = impl.model.link_poses(joints);
  ClearanceReport best;
  best.distance = std::numeric_limits<double>::infinity();
  for (const RobotPart& part : impl.robot) {
    if (part.shape.link == LinkGeometry::kWorld) continue;
    const Eigen::Isometry3d frame = poses[part.shape.link];
    const Eigen::Vector3d centre = frame * part.shape.offset.translation();
    const double radius = bounding_radius(part.shape);
    for (const ScenePart& sp : impl.scene_parts) {
      const Eigen::Vector3d other = sp.object_pose * sp.shape.offset.translation();
      // Bounding spheres give a lower bound: skip pairs that cannot beat the best so far.
      if ((centre - other).norm() - radius - bounding_radius(sp.shape) >= best.distance) continue;
      const DistanceResult d = stap::motion::signed_distance(part.shape, frame, sp.shape, sp.object_pose);
      if (d.distance < best.distance) {
        best.distance = d.distance;
        best.robot_part = part.shape.name;
        best.object = impl.scene[sp.object].name;
        best.robot_point = d.point_a;
        best.object_point = d.point_b;
      }
    }
  }
  return best;
}

double CollisionChecker::max_displacement(const JointVector& a, const JointVector& b) const {
  return (b - a).cwiseAbs().dot(impl_->lever);
}

}  // namespace stap::motion
