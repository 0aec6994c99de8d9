#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "stap_core/errors.hpp"
#include "stap_sim/scene.hpp"

namespace stap::sim::detail {
namespace {

void init_ode_once() {
  static std::once_flag flag;
  std::call_once(flag, [] { dInitODE2(0); });
}

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

// ODE capsules and cylinders lie along their local z; these turn z onto x or y.
Eigen::Isometry3d z_to_x(const Eigen::Vector3d& at) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  t.translation() = at;
  return t;
}
Eigen::Isometry3d z_to_y(const Eigen::Vector3d& at) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  t.translation() = at;
  return t;
}

void to_ode(const Eigen::Matrix3d& r, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = r(i, j);
    out[4 * i + 3] = 0;
  }
}

// A geom part of an object, in the object frame, with its mass share.
struct Part {
  enum Kind { kBox, kCapsule, kSphere } kind;
  Eigen::Isometry3d pose;  // in the object frame; capsule axis = local z
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double length = 0.0;     // capsule cylinder length
  double mass = 0.0;
};

std::vector<Part> object_parts(const SceneObject& object) {
  std::vector<Part> parts;
  const ObjectState& s = object.state;
  switch (object.kind) {
    case ObjectKind::kTable: {
      Part p{Part::kBox, Eigen::Isometry3d::Identity()};
      p.size = Eigen::Vector3d(kTableLengthX, kTableWidthY, kTableThickness);
      parts.push_back(p);
      break;
    }
    case ObjectKind::kBox: {
      Part p{Part::kBox, Eigen::Isometry3d::Identity()};
      p.size = s.box_size;
      p.mass = kBoxMass;
      parts.push_back(p);
      break;
    }
    case ObjectKind::kHook: {
      // Frame = bbox centre (reference objects.py): handle along x at the −y side, head along y at the +x end,
      // a sphere at the joint. Capsules of the reference cylinders' overall lengths keep the same extents.
      const double r = kHookRadius;
      const double handle = s.handle_length > 0 ? s.handle_length : kHookHandleLength;
      const double head = s.head_length > 0 ? s.head_length : kHookHeadLength;
      const double side = s.handle_y > 0 ? -1.0 : 1.0;  // handle_y = −1: handle at −y, head toward +y
      const double x_min = -(handle + r) / 2;
      const double y_handle = side * (-(head + r) / 2 + r);
      const double joint_x = x_min + handle;
      const double total = handle + head + r;
      Part h{Part::kCapsule, z_to_x({x_min + handle / 2, y_handle, 0})};
      h.radius = r;
      h.length = std::max(handle - 2 * r, 1e-4);
      h.mass = kHookMass * handle / total;
      Part d{Part::kCapsule, z_to_y({joint_x, y_handle + side * head / 2, 0})};
      d.radius = r;
      d.length = std::max(head - 2 * r, 1e-4);
      d.mass = kHookMass * head / total;
      Part j{Part::kSphere, translation(joint_x, y_handle, 0)};
      j.radius = r;
      j.mass = kHookMass * r / total;
      parts = {h, d, j};
      break;
    }
    case ObjectKind::kRack: {
      // Frame = centre of the top face (class Rack). Seven parts of equal mass.
      const double t = kRackThickness;
      const double sx = s.box_size.x() > 0 ? s.box_size.x() : kRackSizeX;
      const double sy = s.box_size.y() > 0 ? s.box_size.y() : kRackSizeY;
      const double sz = s.box_size.z() > 0 ? s.box_size.z() : kRackHeight;
      const double m = kRackMass / 7.0;
      Part top{Part::kBox, translation(0, 0, -t / 2)};
      top.size = {sx, sy, t};
      top.mass = m;
      parts.push_back(top);
      const double leg_h = sz - 2 * t;
      for (double lx : {-1.0, 1.0}) {
        for (double ly : {-1.0, 1.0}) {
          Part leg{Part::kBox, translation(lx * (sx - t) / 2, ly * (sy - t) / 2, -t - leg_h / 2)};
          leg.size = {t, t, leg_h};
          leg.mass = m;
          parts.push_back(leg);
        }
      }
      for (double ly : {-1.0, 1.0}) {
        Part bar{Part::kBox, translation(0, ly * (sy - t) / 2, -sz + t / 2)};
        bar.size = {sx, t, t};
        bar.mass = m;
        parts.push_back(bar);
      }
      break;
    }
  }
  return parts;
}

}  // namespace

double ContactRecord::force() const {
  if (feedback == nullptr) return 0.0;
  // ODE fills only the sides that have a body (a static table has none), so take the larger: for a contact
  // between two bodies both sides carry the same magnitude.
  const dReal* a = feedback->f1;
  const dReal* b = feedback->f2;
  return std::sqrt(std::max(a[0] * a[0] + a[1] * a[1] + a[2] * a[2], b[0] * b[0] + b[1] * b[1] + b[2] * b[2]));
}

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.axis() * aa.angle();
}

World::World(const SimulationConfig& config, const motion::PandaModel& model, const WorldSnapshot& state,
             std::uint64_t seed)
    : config_(config), model_(model) {
  init_ode_once();
  // QuickStep reorders constraints with ODE's global generator: reseed per world (ode_notes, Determinism).
  dRandSetSeed(static_cast<unsigned long>(seed));
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, config_.gravity);
  dWorldSetERP(world_, config_.world_erp);
  dWorldSetCFM(world_, config_.world_cfm);
  dWorldSetQuickStepNumIterations(world_, config_.solver_iterations);
  dWorldSetContactSurfaceLayer(world_, config_.surface_layer);
  dWorldSetContactMaxCorrectingVel(world_, config_.max_correcting_velocity);
  // Auto-disable settings are copied into each body at creation, so they must come first (ode_notes P4).
  dWorldSetAutoDisableFlag(world_, 1);
  dWorldSetAutoDisableLinearThreshold(world_, config_.auto_disable_linear);
  dWorldSetAutoDisableAngularThreshold(world_, config_.auto_disable_angular);
  dWorldSetAutoDisableAverageSamplesCount(world_, static_cast<unsigned>(config_.auto_disable_samples));
  dWorldSetAutoDisableSteps(world_, config_.auto_disable_steps);
  dWorldSetAutoDisableTime(world_, 0);

  if (config_.space == "quadtree") {
    const dVector3 center{0.3, 0.0, 0.2, 0};
    const dVector3 extents{2.0, 2.0, 1.2, 0};
    scene_space_ = dQuadTreeSpaceCreate(nullptr, center, extents, 5);
  } else if (config_.space == "hash") {
    scene_space_ = dHashSpaceCreate(nullptr);
    dHashSpaceSetLevels(scene_space_, -5, 1);
  } else {
    scene_space_ = dSimpleSpaceCreate(nullptr);
  }
  robot_space_ = dSimpleSpaceCreate(nullptr);
  contact_group_ = dJointGroupCreate(0);
  contact_buffer_.resize(static_cast<std::size_t>(config_.max_contacts_per_pair));
  feedback_pool_.resize(512);
  tags_.reserve(64);

  create_objects(state);
  create_robot(state);
  if (!state.held_object.empty()) {
    const int held = find_object(state.held_object);
    if (held < 0 || objects_[held].is_static) {
      throw InvalidArgumentError("snapshot holds unknown or static object '" + state.held_object + "'");
    }
    attach(held);
  }
  watched_.assign(objects_.size(), false);
}

World::~World() {
  if (grasp_joint_ != nullptr) dJointDestroy(grasp_joint_);
  dJointGroupDestroy(contact_group_);
  dSpaceDestroy(robot_space_);  // destroys contained geoms (cleanup mode on by default)
  dSpaceDestroy(scene_space_);
  dWorldDestroy(world_);
}

dGeomID World::add_geom(dGeomID geom, dBodyID body, const Eigen::Isometry3d& offset, const GeomTag& tag,
                        dSpaceID space) {
  if (tags_.size() == tags_.capacity()) throw std::logic_error("World: geom tag storage exhausted");
  tags_.push_back(tag);
  dGeomSetData(geom, &tags_.back());
  if (space != nullptr) dSpaceAdd(space, geom);
  if (body != nullptr) {
    dGeomSetBody(geom, body);
    dGeomSetOffsetPosition(geom, offset.translation().x(), offset.translation().y(), offset.translation().z());
    dMatrix3 r;
    to_ode(offset.linear(), r);
    dGeomSetOffsetRotation(geom, r);
  } else {
    dGeomSetPosition(geom, offset.translation().x(), offset.translation().y(), offset.translation().z());
    dMatrix3 r;
    to_ode(offset.linear(), r);
    dGeomSetRotation(geom, r);
  }
  return geom;
}

void World::create_objects(const WorldSnapshot& state) {
  objects_.reserve(state.objects.size());
  for (std::size_t i = 0; i < state.objects.size(); ++i) {
    const SceneObject& spec = state.objects[i];
    ObjectBody ob;
    ob.spec = spec;
    ob.is_static = spec.kind == ObjectKind::kTable;
    const std::vector<Part> parts = object_parts(spec);
    GeomTag tag;
    tag.role = GeomRole::kObject;
    tag.object = static_cast<int>(i);
    tag.friction = ob.is_static ? config_.friction_table : config_.friction_object;
    tag.name = spec.name;
    const Eigen::Isometry3d object_pose = spec.state.pose.isometry();
    if (ob.is_static) {
      for (const Part& p : parts) {
        dGeomID g = dCreateBox(nullptr, p.size.x(), p.size.y(), p.size.z());
        // The table's frame is its centre; geoms are placed in the world directly.
        ob.geoms.push_back(add_geom(g, nullptr, object_pose * p.pose, tag, scene_space_));
      }
      objects_.push_back(std::move(ob));
      continue;
    }
    // Compound body: centre of mass at the body origin (ode_notes P10).
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    double total = 0.0;
    for (const Part& p : parts) {
      com += p.mass * p.pose.translation();
      total += p.mass;
    }
    com /= total;
    ob.body_in_object = translation(com.x(), com.y(), com.z());
    ob.object_in_body = ob.body_in_object.inverse();
    ob.body = dBodyCreate(world_);
    dMass mass;
    dMassSetZero(&mass);
    for (const Part& p : parts) {
      dMass m;
      switch (p.kind) {
        case Part::kBox: dMassSetBoxTotal(&m, p.mass, p.size.x(), p.size.y(), p.size.z()); break;
        case Part::kCapsule: dMassSetCapsuleTotal(&m, p.mass, 3, p.radius, p.length); break;
        case Part::kSphere: dMassSetSphereTotal(&m, p.mass, p.radius); break;
      }
      dMatrix3 r;
      to_ode(p.pose.linear(), r);
      dMassRotate(&m, r);
      const Eigen::Vector3d at = p.pose.translation() - com;
      dMassTranslate(&m, at.x(), at.y(), at.z());
      dMassAdd(&mass, &m);
    }
    // Accumulated translations leave a round-off c ≈ 1e-17; ODE's debug check wants it exactly zero.
    mass.c[0] = mass.c[1] = mass.c[2] = 0;
    dBodySetMass(ob.body, &mass);
    set_body_pose(ob.body, object_pose * ob.body_in_object);
    for (const Part& p : parts) {
      dGeomID g = nullptr;
      switch (p.kind) {
        case Part::kBox: g = dCreateBox(nullptr, p.size.x(), p.size.y(), p.size.z()); break;
        case Part::kCapsule: g = dCreateCapsule(nullptr, p.radius, p.length); break;
        case Part::kSphere: g = dCreateSphere(nullptr, p.radius); break;
      }
      ob.geoms.push_back(add_geom(g, ob.body, ob.object_in_body * p.pose, tag, scene_space_));
    }
    objects_.push_back(std::move(ob));
  }
}

dBodyID World::make_kinematic_body() {
  dBodyID b = dBodyCreate(world_);
  dMass m;
  dMassSetSphereTotal(&m, 1.0, 0.05);
  dBodySetMass(b, &m);
  dBodySetKinematic(b);  // after dBodySetMass, which would make it dynamic again (ode_notes P9)
  dBodySetAutoDisableFlag(b, 0);  // a still hand holding an object must never sleep (ode_notes P4)
  dBodySetGravityMode(b, 0);
  return b;
}

void World::create_robot(const WorldSnapshot& state) {
  const auto add_shape = [&](const motion::LinkGeometry& lg, dBodyID body) {
    dGeomID g = nullptr;
    switch (lg.shape) {
      case motion::LinkGeometry::kCapsule: g = dCreateCapsule(nullptr, lg.radius, lg.length); break;
      case motion::LinkGeometry::kSphere: g = dCreateSphere(nullptr, lg.radius); break;
      case motion::LinkGeometry::kBox:
        g = dCreateBox(nullptr, lg.box_size.x(), lg.box_size.y(), lg.box_size.z());
        break;
    }
    GeomTag tag;
    tag.role = GeomRole::kRobot;
    tag.friction = config_.friction_robot;
    tag.name = lg.name;
    robot_geoms_.push_back(add_geom(g, body, lg.offset, tag, robot_space_));
  };
  // Arm links that can reach objects (config.collision_links, 1-based link numbers), in link order.
  for (int link = 1; link <= 7; ++link) {
    if (std::find(config_.collision_links.begin(), config_.collision_links.end(), link) ==
        config_.collision_links.end()) {
      continue;
    }
    const int frame = link - 1;
    bool any = false;
    for (const motion::LinkGeometry& lg : model_.collision_geometry()) {
      if (lg.link != frame) continue;
      if (!any) {
        robot_links_.push_back(make_kinematic_body());
        robot_link_index_.push_back(frame);
        any = true;
      }
      add_shape(lg, robot_links_.back());
    }
  }
  // Hand: the gripper body boxes (palm, knuckles) in the gripper-base frame.
  hand_ = make_kinematic_body();
  const motion::GripperGeometry& gripper = model_.gripper();
  if (!gripper.body.empty()) {
    for (const motion::LinkGeometry& lg : gripper.body) add_shape(lg, hand_);
  } else {
    for (const motion::LinkGeometry& lg : model_.collision_geometry()) {
      if (lg.link == motion::kHandFrame) add_shape(lg, hand_);
    }
  }
  for (int pad = 0; pad < 2; ++pad) {
    pads_[pad] = make_kinematic_body();
    GeomTag tag;
    tag.role = GeomRole::kPad;
    tag.pad = pad;
    tag.friction = config_.friction_robot;
    tag.name = pad == 0 ? "left pad" : "right pad";
    dGeomID g = dCreateBox(nullptr, gripper.pad_size.x(), gripper.pad_size.y(), gripper.pad_size.z());
    pad_geoms_[pad] = add_geom(g, pads_[pad], Eigen::Isometry3d::Identity(), tag, robot_space_);
    robot_geoms_.push_back(pad_geoms_[pad]);
  }
  motion::JointVector q;
  for (int i = 0; i < 7; ++i) q[i] = state.arm_joints[i];
  const double travel = gripper.travel_from_opening(state.gripper_opening);
  hold_robot(robot_frame(q, {travel, travel}));
}

int World::find_object(const std::string& name) const {
  for (int i = 0; i < object_count(); ++i) {
    if (objects_[i].spec.name == name) return i;
  }
  return -1;
}

void World::set_body_pose(dBodyID body, const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d& p = pose.translation();
  dBodySetPosition(body, p.x(), p.y(), p.z());
  const Eigen::Quaterniond q(pose.linear());
  const dQuaternion dq{q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(body, dq);
}

Eigen::Isometry3d World::body_pose(dBodyID body) {
  const dReal* p = dBodyGetPosition(body);
  const dReal* q = dBodyGetQuaternion(body);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return t;
}

Pose World::object_pose(int i) const {
  const ObjectBody& ob = objects_[i];
  if (ob.is_static) return ob.spec.state.pose;
  const dReal* p = dBodyGetPosition(ob.body);
  const dReal* q = dBodyGetQuaternion(ob.body);
  const Eigen::Quaterniond rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  Pose pose;
  // object = body · object_in_body; the offset is a pure translation (−com), so rotate it.
  pose.orientation = rotation;
  pose.position = Eigen::Vector3d(p[0], p[1], p[2]) + rotation * ob.object_in_body.translation();
  return pose;
}

Eigen::AlignedBox3d World::object_aabb(int i) const {
  Eigen::AlignedBox3d box;
  for (dGeomID g : objects_[i].geoms) {
    dReal aabb[6];
    dGeomGetAABB(g, aabb);
    box.extend(Eigen::Vector3d(aabb[0], aabb[2], aabb[4]));
    box.extend(Eigen::Vector3d(aabb[1], aabb[3], aabb[5]));
  }
  return box;
}

double World::linear_speed(int i) const {
  if (objects_[i].is_static) return 0.0;
  const dReal* v = dBodyGetLinearVel(objects_[i].body);
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

double World::angular_speed(int i) const {
  if (objects_[i].is_static) return 0.0;
  const dReal* v = dBodyGetAngularVel(objects_[i].body);
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

bool World::object_enabled(int i) const {
  return !objects_[i].is_static && dBodyIsEnabled(objects_[i].body) != 0;
}

bool World::object_finite(int i) const {
  if (objects_[i].is_static) return true;
  const dReal* p = dBodyGetPosition(objects_[i].body);
  const dReal* v = dBodyGetLinearVel(objects_[i].body);
  const dReal* w = dBodyGetAngularVel(objects_[i].body);
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(p[k]) || !std::isfinite(v[k]) || !std::isfinite(w[k])) return false;
  }
  // Anything faster than this is a blow-up, not manipulation (ode_notes: healthy runs stay below 5 m/s).
  return linear_speed(i) < 20.0 && angular_speed(i) < 200.0;
}

RobotFrame World::robot_frame(const motion::JointVector& joints, const std::array<double, 2>& pad_travel) const {
  RobotFrame frame;
  const std::array<Eigen::Isometry3d, motion::kNumLinkFrames> poses = model_.link_poses(joints);
  frame.links.reserve(robot_link_index_.size());
  for (int index : robot_link_index_) frame.links.push_back(poses[index]);
  frame.hand = poses[motion::kHandFrame];
  const motion::GripperGeometry& g = model_.gripper();
  frame.end_effector = frame.hand * translation(0, 0, g.pad_joint_z);
  for (int pad = 0; pad < 2; ++pad) {
    const double side = pad == 0 ? -1.0 : 1.0;
    const double travel = std::clamp(pad_travel[pad], g.pad_travel_min, g.pad_travel_max);
    frame.pads[pad] = frame.end_effector * translation(0, side * (g.pad_joint_y - travel), g.pad_box_z);
  }
  return frame;
}

void World::set_kinematic(dBodyID body, const Eigen::Isometry3d& now, const Eigen::Isometry3d* next) {
  set_body_pose(body, now);
  if (next == nullptr) {
    dBodySetLinearVel(body, 0, 0, 0);
    dBodySetAngularVel(body, 0, 0, 0);
    return;
  }
  // Velocity mode (ode_notes P1): the current pose plus the finite-difference twist toward the next one.
  const double inv_dt = 1.0 / config_.time_step;
  const Eigen::Vector3d v = (next->translation() - now.translation()) * inv_dt;
  const Eigen::Vector3d w = rotation_log(next->linear() * now.linear().transpose()) * inv_dt;
  dBodySetLinearVel(body, v.x(), v.y(), v.z());
  dBodySetAngularVel(body, w.x(), w.y(), w.z());
}

void World::drive_robot(const RobotFrame& now, const RobotFrame& next) {
  for (std::size_t i = 0; i < robot_links_.size(); ++i) set_kinematic(robot_links_[i], now.links[i], &next.links[i]);
  set_kinematic(hand_, now.hand, &next.hand);
  for (int pad = 0; pad < 2; ++pad) set_kinematic(pads_[pad], now.pads[pad], &next.pads[pad]);
}

void World::hold_robot(const RobotFrame& frame) {
  for (std::size_t i = 0; i < robot_links_.size(); ++i) set_kinematic(robot_links_[i], frame.links[i], nullptr);
  set_kinematic(hand_, frame.hand, nullptr);
  for (int pad = 0; pad < 2; ++pad) set_kinematic(pads_[pad], frame.pads[pad], nullptr);
}

Eigen::Isometry3d World::hand_pose() const { return body_pose(hand_); }

void World::attach(int object) {
  if (held_ >= 0) throw std::logic_error("World::attach: already holding");
  held_ = object;
  dBodyEnable(objects_[object].body);
  // A still hand holding a still object must not put the object to sleep (ode_notes P4).
  dBodySetAutoDisableFlag(objects_[object].body, 0);
  grasp_joint_ = dJointCreateFixed(world_, nullptr);
  dJointAttach(grasp_joint_, hand_, objects_[object].body);
  dJointSetFixed(grasp_joint_);
}

void World::set_grasp_compliance(double stiffness, double damping) {
  if (grasp_joint_ == nullptr) return;
  compliant_grasp_ = stiffness > 0.0;
  double erp = config_.world_erp;
  double cfm = config_.world_cfm;
  if (compliant_grasp_) {
    // ODE's spring-damper equivalence for a constraint row: the joint then pulls with k·error + c·rate,
    // solved implicitly, so it is stable at any stiffness and time step.
    const double hk = config_.time_step * stiffness;
    erp = hk / (hk + damping);
    cfm = 1.0 / (hk + damping);
  }
  dJointSetFixedParam(grasp_joint_, dParamERP, erp);
  dJointSetFixedParam(grasp_joint_, dParamCFM, cfm);
}

void World::detach() {
  if (grasp_joint_ != nullptr) dJointDestroy(grasp_joint_);
  grasp_joint_ = nullptr;
  compliant_grasp_ = false;
  if (held_ >= 0) {
    dBodySetAutoDisableDefaults(objects_[held_].body);
    dBodyEnable(objects_[held_].body);
  }
  held_ = -1;
}

void World::near_callback(void* data, dGeomID g1, dGeomID g2) {
  static_cast<World*>(data)->collide_pair(g1, g2);
}

void World::collide_pair(dGeomID g1, dGeomID g2) {
  dBodyID b1 = dGeomGetBody(g1);
  dBodyID b2 = dGeomGetBody(g2);
  if (b1 == b2) return;
  const bool dyn1 = b1 != nullptr && dBodyIsKinematic(b1) == 0;
  const bool dyn2 = b2 != nullptr && dBodyIsKinematic(b2) == 0;
  // Static–kinematic and kinematic–kinematic pairs exert nothing on anything (ode_notes near callback).
  if (!dyn1 && !dyn2) return;
  if (config_.skip_sleeping_pairs) {
    const bool awake1 = b1 != nullptr && dBodyIsEnabled(b1) != 0;
    const bool awake2 = b2 != nullptr && dBodyIsEnabled(b2) != 0;
    if (!awake1 && !awake2) return;
  }
  if (b1 != nullptr && b2 != nullptr && dAreConnectedExcluding(b1, b2, dJointTypeContact) != 0) return;
  const auto* t1 = static_cast<const GeomTag*>(dGeomGetData(g1));
  const auto* t2 = static_cast<const GeomTag*>(dGeomGetData(g2));
  const bool robot1 = t1->role != GeomRole::kObject;
  const bool robot2 = t2->role != GeomRole::kObject;
  const bool held1 = !robot1 && t1->object == held_;
  const bool held2 = !robot2 && t2->object == held_;
  // The held object rides on the fixed joint; its contacts with the hand only add jitter (ode_notes P2).
  if ((held1 && robot2) || (held2 && robot1)) return;

  const int n = dCollide(g1, g2, static_cast<int>(contact_buffer_.size()), &contact_buffer_[0].geom,
                         sizeof(dContact));
  if (n <= 0) return;
  const double mu = std::sqrt(t1->friction * t2->friction);
  // Record contacts of the robot or held object against some other object.
  const bool record = robot1 || robot2 || held1 || held2;
  for (int k = 0; k < n; ++k) {
    dContact& c = contact_buffer_[k];
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    c.surface.mu = mu;
    c.surface.soft_erp = config_.contact_soft_erp;
    c.surface.soft_cfm = config_.contact_soft_cfm;
    dJointID j = dJointCreateContact(world_, contact_group_, &c);
    dJointAttach(j, b1, b2);
    if (!record) continue;
    ContactRecord rec;
    // The "object" side is the non-robot, non-held geom.
    const bool side1_is_actor = robot1 || held1;
    const GeomTag* actor = side1_is_actor ? t1 : t2;
    const GeomTag* other = side1_is_actor ? t2 : t1;
    rec.object = other->object;
    rec.by_held = actor->role == GeomRole::kObject;
    rec.robot_part = rec.by_held ? nullptr : actor;
    rec.depth = c.geom.depth;
    if (feedback_used_ < feedback_pool_.size()) {
      rec.feedback = &feedback_pool_[feedback_used_++];
      *rec.feedback = dJointFeedback{};  // bodies left out of this step's islands leave it untouched
      dJointSetFeedback(j, rec.feedback);
    }
    contacts_.push_back(rec);
  }
}

void World::step() {
  contacts_.clear();
  feedback_used_ = 0;
  if (compliant_grasp_ && held_ >= 0) {
    // Gravity compensation, as a torque-controlled arm applies it: without it a soft grasp sags by m·g/k.
    dBodyID held = objects_[held_].body;
    dMass mass;
    dBodyGetMass(held, &mass);
    dBodyAddForce(held, 0.0, 0.0, -mass.mass * config_.gravity);
  }
  dSpaceCollide(scene_space_, this, &World::near_callback);
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space_), reinterpret_cast<dGeomID>(scene_space_), this,
                 &World::near_callback);
  dWorldQuickStep(world_, config_.time_step);
  dJointGroupEmpty(contact_group_);
  ++steps_;
}

void World::query_callback(void* data, dGeomID g1, dGeomID g2) {
  auto* self = static_cast<World*>(data);
  if (self->query_hit_) return;
  const auto* t1 = static_cast<const GeomTag*>(dGeomGetData(g1));
  const auto* t2 = static_cast<const GeomTag*>(dGeomGetData(g2));
  // Exactly one side must be the robot or the held object ("actor"); the other a scene object.
  const auto is_actor = [self](const GeomTag* t) {
    return t->role != GeomRole::kObject || t->object == self->held_;
  };
  if (is_actor(t1) == is_actor(t2)) return;
  const GeomTag* object = is_actor(t1) ? t2 : t1;
  dContactGeom contact;
  if (dCollide(g1, g2, 1, &contact, sizeof(dContactGeom)) > 0) {
    // Resting contact inside the surface layer is not a collision (a held box touching nothing but air
    // is what we test; grazing at 1 mm is the solver's allowance).
    if (contact.depth > self->config_.surface_layer) {
      self->query_hit_ = self->objects_[object->object].spec.name;
    }
  }
}

std::optional<std::string> World::check_collision(const RobotFrame& frame, const Eigen::Isometry3d& held_in_hand) {
  query_hit_.reset();
  // Move the geoms only (kinematic bodies are re-driven before every step anyway).
  hold_robot(frame);
  Eigen::Isometry3d saved_held = Eigen::Isometry3d::Identity();
  if (held_ >= 0) {
    saved_held = body_pose(objects_[held_].body);
    set_body_pose(objects_[held_].body, frame.hand * held_in_hand * objects_[held_].body_in_object);
  }
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space_), reinterpret_cast<dGeomID>(scene_space_), this,
                 &World::query_callback);
  if (held_ >= 0 && !query_hit_) {
    for (dGeomID g : objects_[held_].geoms) {
      dSpaceCollide2(g, reinterpret_cast<dGeomID>(scene_space_), this, &World::query_callback);
      if (query_hit_) break;
    }
  }
  if (held_ >= 0) set_body_pose(objects_[held_].body, saved_held);
  return query_hit_;
}

}  // namespace stap::sim::detail
