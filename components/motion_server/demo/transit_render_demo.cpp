// transit_render_demo [OUTDIR]   (default: the current directory; --help for the options)
//
// Plans a transit path around a 45 cm wall standing across the table (from a top-down pose at (0.5, −0.25,
// 0.25) to one at (0.5, 0.25, 0.25), RRTConnect, default settings) and draws it with stap_render:
//   OUTDIR/transit_planned.png    the planned motion: the end-effector trace, ghost arms at the waypoints
//   OUTDIR/transit_straight.png   the straight joint-space move, which the wall blocks (red subtitle)

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "stap_cli/this_build.hpp"
#include "stap_core/geometry.hpp"
#include "stap_core/snapshot.hpp"
#include "stap_motion/inverse_kinematics.hpp"
#include "stap_motion/transit_planner.hpp"
#include "stap_render/image_io.hpp"
#include "stap_render/render.hpp"

namespace {

using stap::motion::JointVector;

stap::SceneObject object(const std::string& name, stap::ObjectKind kind, const Eigen::Vector3d& position,
                         const Eigen::Vector3d& size) {
  stap::SceneObject o;
  o.name = name;
  o.kind = kind;
  o.state.pose.position = position;
  o.state.box_size = size;
  return o;
}

Eigen::Isometry3d top_down(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = stap::top_down_quaternion(0.0).toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

std::array<double, 7> to_array(const JointVector& q) {
  std::array<double, 7> a;
  for (int j = 0; j < 7; ++j) a[j] = q[j];
  return a;
}

}  // namespace

int render_demo(const std::string& dir) {
  try {
    const stap::motion::PandaModel model;
    const std::vector<stap::SceneObject> scene{
        object("table", stap::ObjectKind::kTable, {0.3, 0.0, -0.025}, Eigen::Vector3d::Zero()),
        object("wall", stap::ObjectKind::kBox, {0.5, 0.0, 0.225}, {0.3, 0.04, 0.45})};
    const auto start_ik = stap::motion::solve_ik(model, top_down(0.5, -0.25, 0.25), stap::motion::PandaModel::home());
    const auto goal_ik = stap::motion::solve_ik(model, top_down(0.5, 0.25, 0.25), stap::motion::PandaModel::home());
    if (!start_ik.ok() || !goal_ik.ok()) throw std::runtime_error("no IK for the start or the goal");
    stap::motion::CollisionChecker checker(model, scene);
    const stap::motion::TransitPlanner planner;
    const stap::motion::TransitResult result = planner.plan(checker, start_ik.joints, goal_ik.joints);
    if (!result.ok()) {
      throw std::runtime_error(std::string("planning failed: ") + stap::motion::asString(result.status) + ": " +
                               result.message);
    }

    stap::WorldSnapshot snapshot;
    snapshot.objects = scene;
    snapshot.arm_joints = to_array(start_ik.joints);
    snapshot.end_effector = stap::Pose::from_isometry(model.end_effector_pose(start_ik.joints));

    stap::render::RenderOptions planned;
    planned.title = "Transit around a wall: RRTConnect + shortcutting";
    char subtitle[200];
    std::snprintf(subtitle, sizeof(subtitle), "%zu waypoints (from %d), %.2f s trajectory, planned in %.1f ms",
                  result.path.size(), result.raw_waypoints, result.trajectory.duration(), 1e3 * result.total_time);
    planned.subtitle = subtitle;
    planned.subtitle_style = stap::render::TextStyle::kSuccess;
    for (const auto& p : result.trajectory.sample_uniform(0.02)) {
      planned.trace.push_back(model.end_effector_pose(p.position).translation());
    }
    for (std::size_t i = 1; i < result.path.size(); ++i) planned.ghost_arm_joints.push_back(to_array(result.path[i]));
    stap::render::write_png(dir + "/transit_planned.png", stap::render::render_scene(snapshot, planned));

    stap::render::RenderOptions straight;
    straight.title = "The straight joint-space move";
    const stap::motion::CollisionReport hit = [&] {
      for (int k = 0; k <= 200; ++k) {
        const JointVector q = start_ik.joints + (k / 200.0) * (goal_ik.joints - start_ik.joints);
        const auto report = checker.check(q);
        if (report.collision) return report;
      }
      return stap::motion::CollisionReport{};
    }();
    straight.subtitle = hit.collision ? hit.robot_part + " hits the " + hit.object : "free";
    straight.subtitle_style = hit.collision ? stap::render::TextStyle::kFailure : stap::render::TextStyle::kNormal;
    for (int k = 0; k <= 50; ++k) {
      const JointVector q = start_ik.joints + (k / 50.0) * (goal_ik.joints - start_ik.joints);
      straight.trace.push_back(model.end_effector_pose(q).translation());
    }
    straight.ghost_arm_joints.push_back(to_array(goal_ik.joints));
    stap::render::write_png(dir + "/transit_straight.png", stap::render::render_scene(snapshot, straight));
    std::cout << "wrote " << dir << "/transit_planned.png and " << dir << "/transit_straight.png (" << subtitle
              << ")\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "transit_render_demo: " << e.what() << "\n";
    return 1;
  }
}

int main(int argc, char** argv) {
  std::string dir = ".";
  stap::cli::Program program("transit_render_demo",
                             "Plans a transit path around a 45 cm wall and draws it: OUTDIR/transit_planned.png "
                             "and OUTDIR/transit_straight.png.",
                             STAP_THIS_BUILD);
  program.option("OUTDIR", dir, "directory for the PNG files (created when missing)");
  program.action([&] { return render_demo(dir); });
  return program.run(argc, argv);
}
