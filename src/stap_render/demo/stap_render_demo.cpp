// stap_render_demo OUTDIR  (--help for the options)
//
// Draws a hand-built Hook Reach 1 scene (table; rack at (0.44, −0.33) with yaw π/2; hook at (0.45, −0.15);
// blue_box beyond the workspace at (0.75, 0.05)) and a fake run of its skeleton
//   pick(hook) → pull(blue_box, hook) → place(hook, table) → pick(blue_box)
// whose last step fails, and writes:
//   OUTDIR/hook_reach_scene.png          the initial scene alone
//   OUTDIR/hook_reach_00.png ... _04.png the initial state and the state after each step
//   OUTDIR/hook_reach_overview.png       the contact sheet
// The states are made up (no simulator): poses are chosen by hand, the arm joints come from inverse kinematics
// of the end-effector poses, and the held hook follows the gripper through a fixed grasp transform.

#include <cmath>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "stap_cli/this_build.hpp"
#include "stap_core/geometry.hpp"
#include "stap_core/snapshot.hpp"
#include "stap_motion/inverse_kinematics.hpp"
#include "stap_motion/panda_model.hpp"
#include "stap_render/image_io.hpp"
#include "stap_render/render.hpp"
#include "stap_render/sequence.hpp"

namespace {

using stap::ObjectKind;
using stap::ObjectState;
using stap::Pose;
using stap::SceneObject;
using stap::WorldSnapshot;

const stap::motion::PandaModel& model() {
  static const stap::motion::PandaModel panda;
  return panda;
}

Pose pose_at(double x, double y, double z, double yaw) {
  Pose pose;
  pose.position = Eigen::Vector3d(x, y, z);
  pose.orientation = stap::yaw_quaternion(yaw);
  return pose;
}

// A top-down end-effector pose. The pads are symmetric, so use whichever of yaw and yaw + π is closer to the
// heading of the point (what the IK documentation recommends).
Eigen::Isometry3d gripper_pose(const Eigen::Vector3d& position, double yaw) {
  const double heading = std::atan2(position.y(), position.x());
  if (std::abs(stap::wrap_angle(yaw - heading)) > M_PI / 2) yaw = stap::wrap_angle(yaw + M_PI);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = stap::top_down_quaternion(yaw).toRotationMatrix();
  pose.translation() = position;
  return pose;
}

std::array<double, 7> ik(const Eigen::Isometry3d& target) {
  const auto result = stap::motion::solve_ik(model(), target, stap::motion::PandaModel::home());
  if (!result.ok()) std::cerr << "stap_render_demo: IK: " << result.message << " (drawing the best configuration)\n";
  std::array<double, 7> q{};
  for (int i = 0; i < 7; ++i) q[i] = result.joints[i];
  return q;
}

// Puts the arm at `ee` (joints by IK) in `state`; the held object, if any, follows through the grasp transform.
void move_gripper(WorldSnapshot* state, const Eigen::Isometry3d& ee) {
  state->arm_joints = ik(ee);
  state->end_effector = Pose::from_isometry(model().end_effector_pose(
      Eigen::Map<const stap::motion::JointVector>(state->arm_joints.data())));
  if (state->holding()) {
    for (auto& object : state->objects) {
      if (object.name == state->held_object) {
        object.state.pose = Pose::from_isometry(state->end_effector.isometry() * state->grasp_transform.isometry());
      }
    }
  }
}

SceneObject& object(WorldSnapshot* state, const std::string& name) {
  for (auto& o : state->objects) {
    if (o.name == name) return o;
  }
  throw std::runtime_error("no object " + name);
}

std::string vector_text(const std::vector<double>& a) {
  std::string text = "[";
  for (size_t i = 0; i < a.size(); ++i) {
    char buffer[16];
    std::snprintf(buffer, sizeof(buffer), "%.2f", a[i]);
    text += buffer;
    if (i + 1 < a.size()) text += ", ";
  }
  return text + "]";
}

}  // namespace

int render_demo(const std::string& out) {
  try {
    namespace render = stap::render;
    WorldSnapshot state;
    state.objects = {
        {"table", ObjectKind::kTable, ObjectState{pose_at(0.3, 0.0, -0.025, 0.0)}},
        {"rack", ObjectKind::kRack, ObjectState::box_shaped(pose_at(0.44, -0.33, 0.16, M_PI / 2), {0.22, 0.32, 0.16})},
        {"hook", ObjectKind::kHook, ObjectState::hook_shaped(pose_at(0.45, -0.15, 0.02, 2.6), 0.2, 0.38, -1.0)},
        {"blue_box", ObjectKind::kBox, ObjectState::box_shaped(pose_at(0.75, 0.05, 0.053, 0.3), {0.05, 0.05, 0.106})},
    };
    move_gripper(&state, model().end_effector_pose(stap::motion::PandaModel::home()));

    std::vector<render::SequenceFrame> frames;
    frames.push_back({state, "0/4 initial state (Hook Reach 1)", true, "", {}, {}});

    // 1. pick(hook): grasp the handle 5 cm from its centre, lift to the pre-pose height.
    {
      const Eigen::Isometry3d hook = object(&state, "hook").state.pose.isometry();
      const Eigen::Vector3d grasp_point = hook * Eigen::Vector3d(-0.05, -0.09, 0.0);
      const Eigen::Isometry3d contact = gripper_pose(grasp_point, 2.6);
      state.held_object = "hook";
      state.grasp_transform = Pose::from_isometry(contact.inverse() * hook);
      state.gripper_opening = 0.04;
      const Eigen::Vector3d pre(grasp_point.x(), grasp_point.y(), 0.4);
      move_gripper(&state, gripper_pose(pre, 2.6));
      frames.push_back({state, "1/4 pick(hook, table) a=" + vector_text({-0.25, 0.0, 0.0, 0.1}), true, "",
                        {pre, grasp_point, pre}, {}});
    }

    // 2. pull(blue_box, hook): hook head behind the box, pull 0.19 m toward the base, lift.
    {
      const Eigen::Vector3d box = object(&state, "blue_box").state.pose.position;
      const double heading = std::atan2(box.y(), box.x());
      const Eigen::Vector2d radial(std::cos(heading), std::sin(heading));
      const Eigen::Isometry3d grasp = state.grasp_transform.isometry();
      auto ee_for_hook_at = [&](double r, double lift) {
        Eigen::Isometry3d hook = Eigen::Isometry3d::Identity();
        hook.linear() = stap::yaw_quaternion(heading).toRotationMatrix();
        hook.translation() = Eigen::Vector3d(box.x() + r * radial.x(), box.y() + r * radial.y(), 0.02);
        hook.translation() -= hook.linear() * Eigen::Vector3d(0.0, 0.01, 0.0);  // head centred on the box
        Eigen::Isometry3d ee = hook * grasp.inverse();
        ee.translation().z() += lift;
        return ee;
      };
      const double reach = -0.13, pull = -0.19;
      std::vector<Eigen::Vector3d> trace = {state.end_effector.position, ee_for_hook_at(reach, 0.38).translation(),
                                            ee_for_hook_at(reach, 0.0).translation(),
                                            ee_for_hook_at(reach + pull, 0.0).translation(),
                                            ee_for_hook_at(reach + pull, 0.38).translation()};
      object(&state, "blue_box").state.pose =
          pose_at(box.x() + pull * radial.x(), box.y() + pull * radial.y(), 0.053, 0.32);
      move_gripper(&state, ee_for_hook_at(reach + pull, 0.38));
      frames.push_back({state, "2/4 pull(blue_box, hook) a=" + vector_text({-0.30, 0.05, 0.0, 0.0}), true, "", trace,
                        {}});
    }

    // 3. place(hook, table): put it down beside the box, open, retract.
    {
      const Eigen::Isometry3d hook_target = pose_at(0.40, 0.23, 0.02, 0.05).isometry();
      const Eigen::Isometry3d ee_contact = hook_target * state.grasp_transform.isometry().inverse();
      Eigen::Isometry3d ee_pre = ee_contact;
      ee_pre.translation().z() = 0.4;
      const std::vector<Eigen::Vector3d> trace = {state.end_effector.position, ee_pre.translation(),
                                                  ee_contact.translation(), ee_pre.translation()};
      object(&state, "hook").state.pose = stap::Pose::from_isometry(hook_target);
      state.held_object.clear();
      state.grasp_transform = Pose();
      state.gripper_opening = stap::kGripperOpenOpening;
      move_gripper(&state, ee_pre);
      frames.push_back({state, "3/4 place(hook, table) a=" + vector_text({0.45, 0.35, 0.2, 0.05}), true, "", trace, {}});
    }

    // 4. pick(blue_box): the grasp offset misses the box by 6 cm; the fingers close on air.
    {
      const Eigen::Isometry3d box = object(&state, "blue_box").state.pose.isometry();
      const Eigen::Vector3d miss = box * Eigen::Vector3d(0.0, 0.06, 0.0);
      const double yaw = stap::yaw_of(Eigen::Quaterniond(box.rotation()));
      const Eigen::Isometry3d contact = gripper_pose(miss, yaw);
      Eigen::Isometry3d pre = contact;
      pre.translation().z() = 0.4;
      const std::vector<Eigen::Vector3d> trace = {state.end_effector.position, pre.translation(),
                                                  contact.translation(), pre.translation()};
      const std::array<double, 7> contact_joints = ik(contact);
      state.gripper_opening = model().gripper().min_opening();
      move_gripper(&state, pre);
      frames.push_back({state, "4/4 pick(blue_box, table) a=" + vector_text({0.0, 0.60, 0.0, 0.0}), false,
                        "no grasp: the fingers closed fully (grasp point 0.06 m beside blue_box)", trace,
                        {contact_joints}});
    }

    render::RenderOptions scene_options;
    scene_options.title = "Hook Reach 1: initial scene (hand-built)";
    scene_options.subtitle = "skeleton: pick(hook) -> pull(blue_box, hook) -> place(hook, table) -> pick(blue_box)";
    const std::string scene_path = out + "/hook_reach_scene.png";
    render::write_png(scene_path, render::render_scene(frames.front().state, scene_options));
    std::cout << scene_path << "\n";
    for (const auto& path : render::write_sequence_pngs(frames, out, "hook_reach")) std::cout << path << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "stap_render_demo: " << e.what() << "\n";
    return 1;
  }
}

int main(int argc, char** argv) {
  std::string out;
  stap::cli::Program program(
      "stap_render_demo", "Writes a hand-built Hook Reach scene and a fake 4-step sequence (last step failed) as PNGs.",
      STAP_THIS_BUILD);
  program.option("OUTDIR", out, "directory for the PNG files (created when missing)").required();
  program.action([&] { return render_demo(out); });
  return program.run(argc, argv);
}
