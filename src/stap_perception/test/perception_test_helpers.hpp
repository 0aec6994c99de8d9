#pragma once
// Shared by the perception tests: the cell's config files and generated, rendered scenes.
#include <cstdlib>
#include <string>

#include "stap_perception/perception.hpp"
#include "stap_perception/synthetic_camera.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"

namespace stap::perception::testing {

inline std::string config_file(const std::string& name) {
  const char* dir = std::getenv("STAP_PERCEPTION_CONFIG_DIR");
  return std::string(dir ? dir : "config/perception") + "/" + name;
}

inline CameraInfo cell_camera() { return load_camera_info(config_file("camera.yaml")); }
inline PerceptionConfig cell_config() { return load_perception_config(config_file("perception.yaml")); }

inline WorldSnapshot task_scene(const std::string& task, std::uint64_t seed) {
  sim::SceneGenerator generator(sim::load_task(task));
  return generator.generate(seed).snapshot;
}

}  // namespace stap::perception::testing
