#pragma once

// Internal: the ODE world of one primitive execution. Not installed; the only file set that includes ODE.
//
// A World is built from a WorldSnapshot, used for one primitive (or one settle) and read back into a
// snapshot. Rebuilding per execution is cheap (tens of µs) and makes the next outcome a pure function of
// (snapshot, call, seed): continuing and restore(snapshot()) go through the same code path, so they are
// bit-identical by construction.

#include <ode/ode.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stap_core/snapshot.hpp"
#include "stap_motion/panda_model.hpp"
#include "stap_sim/simulation_config.hpp"

namespace stap::sim::detail {

enum class GeomRole : std::uint8_t { kObject, kRobot, kPad };

/// Attached to every geom through dGeomSetData.
struct GeomTag {
  GeomRole role = GeomRole::kObject;
  int object = -1;       // index into World::objects() for kObject
  int pad = -1;          // 0 = left (−y), 1 = right (+y) for kPad
  double friction = 0.5;
  std::string name;      // robot part name for messages
};

/// A contact the robot or the held object made with an object this step.
struct ContactRecord {
  int object = -1;            // the touched object (never the held one)
  bool by_held = false;       // true: the held object touched it; false: a robot geom did
  const GeomTag* robot_part = nullptr;  // the robot geom, when !by_held
  double depth = 0.0;
  dJointFeedback* feedback = nullptr;   // filled by the step (may be null when the pool ran out)
  /// Magnitude of the contact force [N] of the last step.
  double force() const;
};

/// One dynamic (or, for the table, static) object.
struct ObjectBody {
  SceneObject spec;
  bool is_static = false;
  dBodyID body = nullptr;
  std::vector<dGeomID> geoms;
  /// Body frame (centre of mass, ODE P10) in the object frame, and its inverse.
  Eigen::Isometry3d body_in_object = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d object_in_body = Eigen::Isometry3d::Identity();
};

/// Poses of every robot body for one arm configuration and pad travel pair.
struct RobotFrame {
  std::vector<Eigen::Isometry3d> links;  // one per robot link body, same order as World::robot_links_
  Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();
  std::array<Eigen::Isometry3d, 2> pads;
  Eigen::Isometry3d end_effector = Eigen::Isometry3d::Identity();
};

class World {
 public:
  /// Builds the world: table and objects in snapshot order, then the robot bodies, then the grasp joint.
  /// Reseeds ODE's global generator with `seed` so QuickStep's constraint shuffling repeats (ode_notes).
  World(const SimulationConfig& config, const motion::PandaModel& model, const WorldSnapshot& state,
        std::uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const SimulationConfig& config() const { return config_; }
  const motion::PandaModel& model() const { return model_; }

  // ---- objects ----
  int object_count() const { return static_cast<int>(objects_.size()); }
  const ObjectBody& object(int i) const { return objects_[i]; }
  int find_object(const std::string& name) const;
  Pose object_pose(int i) const;
  /// World-frame AABB of the object's geoms.
  Eigen::AlignedBox3d object_aabb(int i) const;
  /// Linear and angular speed of a dynamic object (0 for the static table).
  double linear_speed(int i) const;
  double angular_speed(int i) const;
  bool object_enabled(int i) const;
  bool object_finite(int i) const;

  // ---- robot ----
  /// Frame for (joints, pad travels).
  RobotFrame robot_frame(const motion::JointVector& joints, const std::array<double, 2>& pad_travel) const;
  /// Sets every robot body to `now` with the velocity that reaches `next` after one step ("velocity mode").
  void drive_robot(const RobotFrame& now, const RobotFrame& next);
  /// Sets every robot body to `frame` at rest.
  void hold_robot(const RobotFrame& frame);
  /// The pad geoms (for the grasp test).
  dGeomID pad_geom(int pad) const { return pad_geoms_[pad]; }

  // ---- grasp ----
  int held_object() const { return held_; }
  /// Fixed joint hand ↔ object at the current relative pose. Precondition: nothing held.
  void attach(int object);
  void detach();
  /// Makes the grasp joint a spring-damper of `stiffness` [N/m, and N·m/rad on its rotational rows] and
  /// `damping` [N·s/m], with the held object's weight compensated, or rigid again for stiffness 0. No-op
  /// when nothing is held. Pull and Push drag through it (SimulationConfig::drag_stiffness).
  void set_grasp_compliance(double stiffness, double damping);

  // ---- stepping ----
  /// Objects whose contacts with the robot or held object are recorded as approach collisions.
  void set_watched(std::vector<bool> watched) { watched_ = std::move(watched); }
  void step();
  const std::vector<ContactRecord>& contacts() const { return contacts_; }
  long steps() const { return steps_; }
  double time_step() const { return config_.time_step; }

  // ---- collision-only query (no stepping) ----
  /// Places the robot at `frame` (and the held object rigidly with the hand) and returns the name of the
  /// first object that the robot or the held object touches, or nullopt. The world state is restored after.
  std::optional<std::string> check_collision(const RobotFrame& frame, const Eigen::Isometry3d& held_in_hand);

  /// Current hand pose (gripper base) from the kinematic body.
  Eigen::Isometry3d hand_pose() const;

 private:
  static void near_callback(void* data, dGeomID g1, dGeomID g2);
  static void query_callback(void* data, dGeomID g1, dGeomID g2);
  void collide_pair(dGeomID g1, dGeomID g2);
  void create_objects(const WorldSnapshot& state);
  void create_robot(const WorldSnapshot& state);
  dBodyID make_kinematic_body();
  dGeomID add_geom(dGeomID geom, dBodyID body, const Eigen::Isometry3d& offset, const GeomTag& tag,
                   dSpaceID space);
  static void set_body_pose(dBodyID body, const Eigen::Isometry3d& pose);
  static Eigen::Isometry3d body_pose(dBodyID body);
  void set_kinematic(dBodyID body, const Eigen::Isometry3d& now, const Eigen::Isometry3d* next);

  const SimulationConfig& config_;
  const motion::PandaModel& model_;
  dWorldID world_ = nullptr;
  dSpaceID scene_space_ = nullptr;
  dSpaceID robot_space_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  dJointID grasp_joint_ = nullptr;
  int held_ = -1;
  bool compliant_grasp_ = false;

  std::vector<ObjectBody> objects_;
  std::vector<int> robot_link_index_;   // PandaModel link frame of each link body
  std::vector<dBodyID> robot_links_;
  dBodyID hand_ = nullptr;
  std::array<dBodyID, 2> pads_{};
  std::array<dGeomID, 2> pad_geoms_{};
  std::vector<dGeomID> robot_geoms_;
  // Tags live in a vector reserved up front; geoms hold raw pointers into it.
  std::vector<GeomTag> tags_;

  std::vector<dContact> contact_buffer_;
  std::vector<ContactRecord> contacts_;
  std::vector<dJointFeedback> feedback_pool_;
  std::size_t feedback_used_ = 0;
  std::vector<bool> watched_;
  long steps_ = 0;

  // Collision-query scratch.
  std::optional<std::string> query_hit_;
};

/// Rotation vector of R (world frame), for angular velocities and orientation errors.
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& rotation);

}  // namespace stap::sim::detail
