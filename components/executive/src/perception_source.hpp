#pragma once

// solve_v2 with initial_state_source INITIAL_STATE_PERCEPTION: the executive plans from what the camera sees
// and observes through it after every step, while sim_server executes (perception_server/perceived_task.hpp).
// On the simulated cell the camera renders sim_server's true world (perception_camera synthetic); on a real
// cell perception_server takes its own frames (perception_camera source).

#include "executive/executive.hpp"
#include "perception_server/perceived_task.hpp"
#include "stap_interfaces/msg/SolveV2.h"

namespace executive {

/// The PerceivedTask of a request: the executive's perception parameters, the request's seed for the camera
/// noise, and its render_directory (when set) for the camera views and overlays.
perception_server::PerceivedTaskOptions perception_options(const ExecutiveConfig& config,
                                                          const stap::msg::SolveRequestV2& request);

}  // namespace executive
