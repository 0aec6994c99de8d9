#include "perception_source.hpp"

namespace executive {

perception_server::PerceivedTaskOptions perception_options(const ExecutiveConfig& config,
                                                          const stap::msg::SolveRequestV2& request) {
  perception_server::PerceivedTaskOptions options;
  options.perception_service = config.perception_service;
  options.synthetic_camera = config.perception_camera == "synthetic";
  options.noise = config.perception_noise;
  options.seed = request.seed();
  options.view_directory = request.render_directory();
  const std::string name = !request.problem().empty() ? request.problem() : !request.task().empty() ? request.task() : "solve";
  options.view_stem = name + "_seed" + std::to_string(request.seed()) + "_camera";
  options.timeout = std::chrono::milliseconds(static_cast<long long>(config.perception_call_timeout_s * 1000));
  return options;
}

}  // namespace executive
