// The world through the camera for the executive: a robot's snapshot rendered, perceived by a
// perception_server over DDS, the objects as seen and the arm and held object from the robot, a hidden object
// remembered until a step moves it; no server and perception's own errors named; a square box's yaw in the
// robot's representative. Domains 135 and 154 belong to this file.
#include <gtest/gtest.h>

#include "perception_server/perceived_task.hpp"
#include "perception_server/perception_server.hpp"
#include "scenes.hpp"
#include "stap_core/errors.hpp"
#include "stap_core/geometry.hpp"
#include "stap_dds/testing.hpp"
#include "stap_perception/box_fit.hpp"

namespace perception_server {
namespace {

namespace fs = std::filesystem;

/// A robot that stays where it is: its snapshot is the scene, a step only counts.
class StillRobot : public stap::TaskSimulator {
 public:
  explicit StillRobot(stap::WorldSnapshot s) : state(std::move(s)) {}
  stap::WorldSnapshot snapshot() const override { return state; }
  void restore(const stap::WorldSnapshot& s) override { state = s; }
  stap::TaskStepOutcome execute(const stap::SkeletonStep&, const stap::ActionVector&) override {
    ++steps;
    stap::TaskStepOutcome outcome;
    outcome.reward = 1.0;
    outcome.state = state;
    return outcome;
  }
  stap::WorldSnapshot state;
  int steps = 0;
};

TEST(PerceivedTask, ObservesThroughPerceptionServerWithTheRobotsOwnState) {
  auto participant = stap::dds::testing::client_participant(135);
  StillRobot robot(testing::render_scene("hook_reach_1", 2).snapshot);
  EXPECT_THROW(PerceivedTask(participant, robot, {}), stap::FailedPreconditionError) << "no perception_server yet";

  auto server = stap::dds::testing::make_component<PerceptionServer>("perception", 135);
  server->bring_up();
  PerceivedTaskOptions options;
  options.seed = 4;
  options.view_directory = testing::fresh_directory("perceived_views").string();
  PerceivedTask task(participant, robot, options);

  robot.state.arm_joints[0] = 0.25;
  robot.state.held_object = "hook";  // the hand's knowledge wins over the camera's view of the hook
  robot.state.objects[2].state.pose.position.z() += 0.1;
  const stap::WorldSnapshot seen = task.snapshot();
  EXPECT_DOUBLE_EQ(seen.arm_joints[0], 0.25);
  EXPECT_EQ(seen.held_object, "hook");
  ASSERT_EQ(seen.objects.size(), robot.state.objects.size());
  for (std::size_t i = 0; i < seen.objects.size(); ++i) {
    EXPECT_EQ(seen.objects[i].name, robot.state.objects[i].name) << "the robot's order";
    const double error = (seen.objects[i].state.pose.position - robot.state.objects[i].state.pose.position).norm();
    if (seen.objects[i].name == "hook") {
      EXPECT_EQ(error, 0.0) << "the held hook is the robot's";
    } else if (seen.objects[i].name != "table") {
      EXPECT_LT(error, 0.01) << seen.objects[i].name << " seen through the noisy camera";
      EXPECT_GT(error, 0.0) << seen.objects[i].name << " is perceived, not copied";
    }
  }
  const stap::TaskStepOutcome outcome = task.execute({"pick", {"hook", "table"}}, stap::ActionVector::Zero());
  EXPECT_EQ(robot.steps, 1);
  EXPECT_EQ(outcome.state.objects.size(), robot.state.objects.size());
  EXPECT_EQ(task.views(), 2u);
  EXPECT_TRUE(fs::exists(fs::path(options.view_directory) / "perception_view1.png"));
  EXPECT_TRUE(fs::exists(fs::path(options.view_directory) / "perception_overlay1.png"));

  // The rack out of the camera's view: remembered as last seen, until a step moves it.
  ASSERT_EQ(outcome.state.objects[1].name, "rack");
  const Eigen::Vector3d rack_seen = outcome.state.objects[1].state.pose.position;
  robot.state.objects[1].state.pose.position.x() += 5.0;
  stap::WorldSnapshot hidden = task.snapshot();
  ASSERT_EQ(hidden.objects.size(), robot.state.objects.size());
  EXPECT_EQ(hidden.objects[1].state.pose.position, rack_seen) << "the rack as last seen";
  hidden = task.execute({"push", {"rack", "hook"}}, stap::ActionVector::Zero()).state;
  EXPECT_EQ(hidden.objects.size(), robot.state.objects.size() - 1) << "moved since it was seen: not guessed";
  for (const auto& o : hidden.objects) EXPECT_NE(o.name, "rack");

  // perception's cause comes through: here a real cell's camera (perception_server's own frames) that has
  // sent nothing yet.
  options.synthetic_camera = false;
  PerceivedTask real_cell(participant, robot, options);
  try {
    real_cell.snapshot();
    FAIL() << "observed without a frame";
  } catch (const stap::FailedPreconditionError& e) {
    EXPECT_NE(std::string(e.what()).find("no image on rt/stap/camera/image"), std::string::npos) << e.what();
  }
  server->shut_down();
  fs::remove_all(options.view_directory);
}

// A square box turned by a quarter turn looks the same to the camera, but the robot executes a pick at offset
// (x, y) in its own frame of the box: the perceived yaw must be the robot's representative, not the camera's
// (−45°, 45°] one (planning Constrained Packing from perception failed on that).
TEST(PerceivedTask, ABoxsYawIsTheRobotsRepresentativeOfWhatTheCameraSees) {
  auto server = stap::dds::testing::make_component<PerceptionServer>("perception", 154);
  server->bring_up();
  auto participant = stap::dds::testing::client_participant(154);
  StillRobot robot(testing::render_scene("constrained_packing_1", 3).snapshot);
  // The same physical scene, the boxes' frames one, two and three quarter turns from the camera's (−45°, 45°].
  int turns = 0;
  for (stap::SceneObject& o : robot.state.objects) {
    if (o.kind != stap::ObjectKind::kBox) continue;
    ++turns;
    const double yaw = stap::perception::symmetric_yaw(stap::yaw_of(o.state.pose.orientation), o.state.box_size);
    o.state.pose.orientation = stap::yaw_quaternion(yaw + turns * M_PI / 2);
  }
  ASSERT_EQ(turns, 3);
  PerceivedTaskOptions options;
  options.seed = 2;
  PerceivedTask task(participant, robot, options);
  const stap::WorldSnapshot before = task.snapshot();
  const stap::WorldSnapshot after = task.execute({"pick", {"yellow_box", "table"}}, stap::ActionVector::Zero()).state;
  for (const stap::WorldSnapshot& seen : {before, after}) {
    int boxes = 0;
    for (const stap::SceneObject& o : seen.objects) {
      if (o.kind != stap::ObjectKind::kBox) continue;
      ++boxes;
      const stap::SceneObject* truth = robot.state.find_object(o.name);
      ASSERT_NE(truth, nullptr) << o.name;
      const double error = std::remainder(stap::yaw_of(o.state.pose.orientation) -
                                              stap::yaw_of(truth->state.pose.orientation), 2 * M_PI);
      // The noisy camera's own yaw error stays within a few degrees; a wrong representative is 90° or more.
      EXPECT_LT(std::abs(error), 0.1) << o.name << ": perceived yaw " << stap::yaw_of(o.state.pose.orientation)
                                       << ", the robot's " << stap::yaw_of(truth->state.pose.orientation);
    }
    EXPECT_EQ(boxes, 3) << "every box seen";
  }
  server->shut_down();
}

}  // namespace
}  // namespace perception_server
