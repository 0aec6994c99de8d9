#pragma once
// Shared by perception_server's tests: the cell's config files and camera views of generated scenes (the
// synthetic camera, no noise), written to a fresh directory when needed.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "stap_perception/synthetic_camera.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"

namespace perception_server::testing {

inline std::string config_file(const std::string& name) {
  const char* dir = std::getenv("STAP_PERCEPTION_CONFIG_DIR");
  return std::string(dir ? dir : "config/perception") + "/" + name;
}

struct Scene {
  stap::WorldSnapshot snapshot;
  cv::Mat image;
};

inline Scene render_scene(const std::string& task, std::uint64_t seed) {
  using namespace stap::perception;
  stap::sim::SceneGenerator generator(stap::sim::load_task(task));
  Scene scene;
  scene.snapshot = generator.generate(seed).snapshot;
  const SyntheticCamera camera(load_camera_info(config_file("camera.yaml")),
                               load_perception_config(config_file("perception.yaml")));
  scene.image = camera.render(scene.snapshot, NoiseModel::none(), seed).image;
  return scene;
}

/// A fresh, empty directory under the system's temporary directory.
inline std::filesystem::path fresh_directory(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   (name + "_" + std::to_string(::getpid()) + "_" + std::to_string(std::rand()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The world position of `name` in `snapshot` (the test fails when absent).
inline Eigen::Vector3d position_of(const stap::WorldSnapshot& snapshot, const std::string& name) {
  for (const auto& o : snapshot.objects) {
    if (o.name == name) return o.state.pose.position;
  }
  ADD_FAILURE() << name << " not in the scene";
  return Eigen::Vector3d::Zero();
}

}  // namespace perception_server::testing
