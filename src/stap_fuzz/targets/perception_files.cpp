// Perception's files: the camera YAML (ROS camera-info format, config/perception/camera.yaml), a separator
// line, then the perception config (config/perception/perception.yaml); a pipeline is built from the pair
// as perception_server does at start-up. Refusals are stap::ConfigError naming the key and
// stap::InvalidArgumentError (a camera the pipeline cannot use).

#include "fuzz_support.hpp"
#include "stap_core/errors.hpp"
#include "stap_perception/camera_model.hpp"
#include "stap_perception/perception.hpp"
#include "stap_perception/perception_config.hpp"
#include "temp_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = stap::fuzz::split_parts(std::string_view(reinterpret_cast<const char*>(data), size), 2);
  try {
    const stap::perception::CameraInfo camera = stap::perception::parse_camera_info(parts[0], "fuzz camera");
    (void)stap::perception::parse_camera_info(stap::perception::camera_info_to_yaml(camera), "round trip");
    if (parts.size() < 2) return 0;
    const auto path = stap::fuzz::write_scratch("perception.yaml", parts[1]);
    const stap::perception::PerceptionConfig config = stap::perception::load_perception_config(path.string());
    const stap::perception::Perception perception(camera, config);
    (void)perception.camera();
  } catch (const stap::ConfigError& e) {
    stap::fuzz::refused(e);
  } catch (const stap::InvalidArgumentError& e) {
    stap::fuzz::refused(e);
  }
  return 0;
}
