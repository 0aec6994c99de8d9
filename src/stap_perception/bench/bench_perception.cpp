// The whole perception pipeline (tags, camera pose, tagged objects, segmentation, box fits) on one core, on a
// 640x480 synthetic image with the noise model: Hook Reach 1 and Constrained Packing 1 scenes, the AprilTag
// detector at decimate 1 and 2. Targets: >= 15 frames/s at decimate 1, >= 30 frames/s at decimate 2.
// frames_per_s is over CPU time (the machine this runs on is shared; wall time is in the Time column).
#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>

#include "stap_perception/perception.hpp"
#include "stap_perception/synthetic_camera.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"

namespace {

using namespace stap::perception;

std::string config_file(const std::string& name) {
  const char* dir = std::getenv("STAP_PERCEPTION_CONFIG_DIR");
  return std::string(dir && *dir ? dir : STAP_PERCEPTION_INSTALLED_CONFIG) + "/" + name;
}

void BM_Perceive(benchmark::State& state, const std::string& task) {
  const CameraInfo camera = load_camera_info(config_file("camera.yaml"));
  PerceptionConfig config = load_perception_config(config_file("perception.yaml"));
  config.apriltag.detector.decimate = static_cast<double>(state.range(0));
  config.apriltag.detector.threads = 1;
  stap::sim::SceneGenerator generator(stap::sim::load_task(task));
  const SyntheticCamera synthetic(camera, config);
  const SyntheticView view = synthetic.render(generator.generate(0).snapshot, NoiseModel{}, 0);
  const Perception perception(view.believed_camera, config);
  std::size_t objects = 0;
  for (auto _ : state) {
    const PerceptionResult r = perception.perceive(view.image);
    objects = r.objects.size();
    benchmark::DoNotOptimize(objects);
  }
  state.counters["objects"] = static_cast<double>(objects);
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Perceive, hook_reach_1, std::string("hook_reach_1"))->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Perceive, constrained_packing_1, std::string("constrained_packing_1"))->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
