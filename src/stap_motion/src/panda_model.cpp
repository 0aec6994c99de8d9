#include "stap_motion/panda_model.hpp"

#include <cmath>

#include "stap_core/snapshot.hpp"

namespace stap::motion {

namespace {

// Modified DH rows (a_i, d_i, α_i) of joints 1..7; α is stored as its sign times π/2 so that the constant
// rotations Rx(α) are built from exact 0/±1 entries (cos(π/2) in floating point is 6e-17, not 0).
struct DhRow {
  double a;
  double d;
  int alpha_quarter_turns;  // α = alpha_quarter_turns · π/2
};
constexpr DhRow kDh[7] = {{0.0, 0.333, 0},  {0.0, 0.0, -1},     {0.0, 0.316, 1}, {0.0825, 0.0, 1},
                          {-0.0825, 0.384, -1}, {0.0, 0.0, 1}, {0.088, 0.0, 1}};
constexpr double kFlangeOffset = 0.107;
constexpr double kEndEffectorOffset = 0.251;

// A rigid frame as rotation + translation; cheaper to compose by hand than through Isometry3d's 4×4 path.
struct Frame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

// frame ← frame · Rx(α) Tx(a) Rz(q) Tz(d).
void advance(Frame* frame, const DhRow& row, double q) {
  Eigen::Matrix3d& r = frame->rotation;
  // Tx(a): translation along the current x axis (Rx leaves x unchanged, so order within Rx·Tx is free).
  frame->translation += row.a * r.col(0);
  // Rx(±π/2): y' = ±z, z' = ∓y.
  if (row.alpha_quarter_turns == 1) {
    const Eigen::Vector3d y = r.col(1);
    r.col(1) = r.col(2);
    r.col(2) = -y;
  } else if (row.alpha_quarter_turns == -1) {
    const Eigen::Vector3d y = r.col(1);
    r.col(1) = -r.col(2);
    r.col(2) = y;
  }
  // Rz(q): rotate the x and y columns.
  const double c = std::cos(q);
  const double s = std::sin(q);
  const Eigen::Vector3d x = r.col(0);
  r.col(0) = c * x + s * r.col(1);
  r.col(1) = -s * x + c * r.col(1);
  // Tz(d): along the joint axis.
  frame->translation += row.d * r.col(2);
}

Eigen::Isometry3d to_isometry(const Frame& frame) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = frame.rotation;
  transform.translation() = frame.translation;
  return transform;
}

Eigen::Isometry3d offset_along_z(const Frame& frame, double offset) {
  Eigen::Isometry3d transform = to_isometry(frame);
  transform.translation() += offset * frame.rotation.col(2);
  return transform;
}

// The arm's collision capsules, link by link (frames at the zero configuration: link1 at z = 0.333 with the
// body below it; link2 at the shoulder, upper arm along −y2; link3 at the elbow height, upper arm along −z3;
// link4 at the elbow, forearm start along +y4 towards x4 = −0.0825; link5 at the wrist, forearm along −z5;
// link6 at the wrist, link-7 offset along +x6; link7 with z7 pointing towards the flange at z7 = 0.107).
// Radii 0.065–0.075 cover housings about 0.12–0.13 m across with ~1 cm to spare.
std::vector<LinkGeometry> make_arm_geometry(const GripperGeometry& gripper) {
  std::vector<LinkGeometry> geometry;
  // Base (fixed, world frame): a box over the 0.2 m-wide foot and the cable outlet behind it, 5 mm above
  // the table top so the base never "touches" the table it stands on.
  geometry.push_back(box_at(LinkGeometry::kWorld, {-0.04, 0.0, 0.075}, {0.28, 0.22, 0.14}, "link0_base"));
  geometry.push_back(capsule_between(0, {0, 0, -0.19}, {0, 0, -0.05}, 0.075, "link1"));
  geometry.push_back(capsule_between(1, {0, 0, -0.07}, {0, 0, 0.07}, 0.075, "link2_shoulder"));
  geometry.push_back(capsule_between(1, {0, -0.04, 0}, {0, -0.19, 0}, 0.07, "link2_upper_arm"));
  geometry.push_back(capsule_between(2, {0, 0, -0.21}, {0, 0, -0.04}, 0.07, "link3_upper_arm"));
  geometry.push_back(capsule_between(3, {0, 0, -0.07}, {0, 0, 0.07}, 0.075, "link4_elbow"));
  geometry.push_back(capsule_between(3, {0, 0, 0}, {-0.0825, 0.10, 0}, 0.07, "link4_forearm_base"));
  geometry.push_back(capsule_between(4, {0, 0, -0.33}, {0, 0, -0.12}, 0.07, "link5_forearm"));
  geometry.push_back(capsule_between(4, {0, 0.075, -0.21}, {0, 0.075, -0.06}, 0.04, "link5_wrist_web"));
  geometry.push_back(capsule_between(5, {0, 0, -0.06}, {0, 0, 0.025}, 0.07, "link6_wrist"));
  geometry.push_back(capsule_between(5, {0.0, 0, 0}, {0.088, 0, 0}, 0.06, "link6_offset"));
  geometry.push_back(capsule_between(6, {0, 0, 0.0}, {0, 0, 0.08}, 0.06, "link7"));
  geometry.insert(geometry.end(), gripper.body.begin(), gripper.body.end());
  return geometry;
}

}  // namespace

PandaModel::PandaModel() {
  limits_.lower << -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973;
  limits_.upper << 2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973;
  limits_.max_velocity << 2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61;
  limits_.max_acceleration << 15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0;
  collision_geometry_ = make_arm_geometry(gripper_);
}

JointVector PandaModel::home() {
  JointVector q;
  for (int i = 0; i < 7; ++i) q[i] = stap::kHomeArmJoints[i];
  return q;
}

bool PandaModel::within_limits(const JointVector& joints, double tolerance) const {
  for (int i = 0; i < 7; ++i) {
    if (!std::isfinite(joints[i])) return false;
    if (joints[i] < limits_.lower[i] - tolerance || joints[i] > limits_.upper[i] + tolerance) return false;
  }
  return true;
}

JointVector PandaModel::clamp_to_limits(const JointVector& joints) const {
  return joints.cwiseMax(limits_.lower).cwiseMin(limits_.upper);
}

std::array<Eigen::Isometry3d, kNumLinkFrames> PandaModel::link_poses(const JointVector& joints) const {
  std::array<Eigen::Isometry3d, kNumLinkFrames> poses;
  Frame frame;
  for (int i = 0; i < 7; ++i) {
    advance(&frame, kDh[i], joints[i]);
    poses[i] = to_isometry(frame);
  }
  poses[kHandFrame] = offset_along_z(frame, kFlangeOffset);
  return poses;
}

Eigen::Isometry3d PandaModel::flange_pose(const JointVector& joints) const {
  Frame frame;
  for (int i = 0; i < 7; ++i) advance(&frame, kDh[i], joints[i]);
  return offset_along_z(frame, kFlangeOffset);
}

Eigen::Isometry3d PandaModel::end_effector_pose(const JointVector& joints) const {
  Frame frame;
  for (int i = 0; i < 7; ++i) advance(&frame, kDh[i], joints[i]);
  return offset_along_z(frame, kEndEffectorOffset);
}

void PandaModel::end_effector_pose_and_jacobian(const JointVector& joints, Eigen::Isometry3d* pose,
                                                Eigen::Matrix<double, 6, 7>* jacobian) const {
  // Joint i turns about the z axis of DH frame i, through that frame's origin (Tz(d) keeps it on the axis).
  Eigen::Matrix<double, 3, 7> axes;
  Eigen::Matrix<double, 3, 7> origins;
  Frame frame;
  for (int i = 0; i < 7; ++i) {
    advance(&frame, kDh[i], joints[i]);
    axes.col(i) = frame.rotation.col(2);
    origins.col(i) = frame.translation;
  }
  const Eigen::Vector3d point = frame.translation + kEndEffectorOffset * frame.rotation.col(2);
  if (pose != nullptr) {
    *pose = to_isometry(frame);
    pose->translation() = point;
  }
  if (jacobian != nullptr) {
    for (int i = 0; i < 7; ++i) {
      const Eigen::Vector3d axis = axes.col(i);
      jacobian->block<3, 1>(0, i) = axis.cross(point - origins.col(i));
      jacobian->block<3, 1>(3, i) = axis;
    }
  }
}

Eigen::Matrix<double, 6, 7> PandaModel::jacobian(const JointVector& joints) const {
  Eigen::Matrix<double, 6, 7> result;
  end_effector_pose_and_jacobian(joints, nullptr, &result);
  return result;
}

Eigen::Vector3d PandaModel::shoulder_position() { return Eigen::Vector3d(0.0, 0.0, kDh[0].d); }

double PandaModel::max_reach() {
  // Shoulder → elbow, elbow → wrist and wrist → end effector, each the hypotenuse of its two offsets.
  const double upper_arm = std::hypot(kDh[2].d, kDh[3].a);
  const double forearm = std::hypot(kDh[4].d, kDh[4].a);
  const double hand = std::hypot(kDh[6].a, kEndEffectorOffset);
  return upper_arm + forearm + hand;
}

}  // namespace stap::motion
