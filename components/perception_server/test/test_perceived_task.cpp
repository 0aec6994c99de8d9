// The world through the camera for the executive: a robot's snapshot rendered, perceived by a
// perception_server over DDS, the objects as seen and the arm and held object from the robot, a hidden object
// remembered until a step moves it; no server and perception's own errors named. Domain 135 belongs to this file.
#include <gtest/gtest.h>

#include "perception_server/perceived_task.hpp"
#include "perception_server/perception_server.hpp"
#include "scenes.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/testing.hpp"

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

}  // namespace
}  // namespace perception_server
