#pragma once

/// @file
/// The world as the camera sees it, for whoever plans and executes (the executive): a stap::TaskSimulator
/// that executes on the robot it wraps (sim_server, or a real arm's server) and observes through
/// perception_server. Objects come from the camera; the arm, the gripper and the held object from the robot
/// itself (its proprioception: a real arm knows what it holds, the camera may not see it in the fingers).
/// An object hidden now (the hand over the rack's tags, boxes on them) keeps its last perceived state as long
/// as no executed step has moved it (was its first argument) since; one never seen is absent, never guessed.
/// A box's yaw, which the camera fixes only modulo its footprint's symmetry, is given as the equivalent yaw nearest
/// the robot's own for that box (the robot executes primitives in its frame of the box); a box the robot does not
/// know keeps the camera's.
///
/// On the simulated cell the camera is the synthetic one: the robot's true snapshot is rendered with the
/// noise model and sent in the perceive request (closed loop through the camera: the simulator renders its
/// true state, perception reads it back). On a real cell (synthetic_camera false) perception_server takes its
/// own next frame.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "stap_core/task_simulator.hpp"
#include "stap_dds/participant.hpp"

namespace perception_server {

struct PerceivedTaskOptions {
  std::string perception_service = "perception";  ///< the perception_server's name
  bool synthetic_camera = true;   ///< render the robot's snapshot; false: perception_server's own frames
  bool noise = true;              ///< the synthetic camera's noise model (stap_perception's NoiseModel{})
  std::uint64_t seed = 0;         ///< noise of view k: seed * 1000 + k
  std::string camera_file;        ///< the synthetic camera's true camera ("" = perception_config_dir())
  std::string perception_file;    ///< its tag layout ("" = perception_config_dir())
  std::string view_directory;     ///< "" = none; else <view_stem>_view<k>.png and _overlay<k>.png go here
  std::string view_stem = "perception";
  std::chrono::milliseconds timeout{30000};
};

class PerceivedTask : public stap::TaskSimulator {
 public:
  /// @throws stap::FailedPreconditionError when no perception_server of that name is in the graph (2 s);
  ///         stap::ConfigError / stap::InvalidArgumentError for the synthetic camera's files.
  PerceivedTask(std::shared_ptr<stap::dds::Participant> participant, stap::TaskSimulator& robot,
                PerceivedTaskOptions options);
  ~PerceivedTask() override;

  stap::WorldSnapshot snapshot() const override { return observe(robot_.snapshot()); }
  void restore(const stap::WorldSnapshot& snapshot) override { robot_.restore(snapshot); }
  /// Executes on the robot; the outcome's state is what the camera sees afterwards.
  stap::TaskStepOutcome execute(const stap::SkeletonStep& step, const stap::ActionVector& action) override;

  /// What the camera sees of `robot_state` (the robot's own snapshot: the truth on the simulated cell): the
  /// objects perception reports, in the robot's order (hidden ones as remembered, see above, otherwise absent;
  /// ones only the camera saw follow), the held object and the arm from the robot.
  /// @throws stap::FailedPreconditionError naming perception's cause (no table tag in view, a bad frame, no
  ///         answer).
  stap::WorldSnapshot observe(const stap::WorldSnapshot& robot_state) const;

  /// Views perceived so far.
  std::size_t views() const;

 private:
  struct Impl;
  stap::TaskSimulator& robot_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace perception_server
