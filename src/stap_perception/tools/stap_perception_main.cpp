// stap_perception: the perception library from the command line.
//
//   stap_perception calibrate IMAGE LABELS --label NAME=VALUE...   HSV thresholds from a labelled image (YAML)
//   stap_perception perceive IMAGE [--overlay FILE]                one image through the pipeline
//   stap_perception render TASK --seed N --out DIR                 a generated scene through the synthetic camera
//   stap_perception evaluate [--scenes 200]                        the accuracy figures on generated scenes
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "stap_cli/cli.hpp"
#include "stap_cli/this_build.hpp"
#include "stap_perception/color_calibration.hpp"
#include "stap_perception/perception.hpp"
#include "stap_perception/synthetic_camera.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"

namespace stap::perception::tools {

std::string default_config_file(const std::string& name) {
  const char* dir = std::getenv("STAP_PERCEPTION_CONFIG_DIR");
  return std::string(dir && *dir ? dir : STAP_PERCEPTION_INSTALLED_CONFIG) + "/" + name;
}

namespace {

std::string or_default(const std::string& value, const char* name) {
  return value.empty() ? default_config_file(name) : value;
}

void write_image(const std::string& path, const cv::Mat& image) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  if (!cv::imwrite(path, image)) throw InvalidArgumentError("cannot write image '" + path + "'");
}

cv::Mat read_image(const std::string& path, int flags) {
  cv::Mat image = cv::imread(path, flags);
  if (image.empty()) throw InvalidArgumentError("cannot read image '" + path + "'");
  return image;
}

int calibrate(const std::string& image_path, const std::string& labels_path, const std::vector<std::string>& labels) {
  const cv::Mat image = read_image(image_path, cv::IMREAD_COLOR);
  const cv::Mat label_image = read_image(labels_path, cv::IMREAD_GRAYSCALE);
  std::printf("# thresholds from %s (labels %s); paste under boxes: in perception.yaml\nboxes:\n", image_path.c_str(),
              labels_path.c_str());
  for (const std::string& entry : labels) {
    const auto eq = entry.find('=');
    if (eq == std::string::npos) throw InvalidArgumentError("--label wants NAME=VALUE, got '" + entry + "'");
    const std::string name = entry.substr(0, eq);
    const int value = std::stoi(entry.substr(eq + 1));
    const BoxColorConfig c = calibrate_color(image, label_image, value, name);
    const ThresholdQuality q = threshold_quality(image, label_image, value, c);
    std::printf("  - {name: %s, hsv_min: [%d, %d, %d], hsv_max: [%d, %d, %d]}  # %.1f %% of its pixels, %.3f %% of others\n",
                name.c_str(), c.hsv_min[0], c.hsv_min[1], c.hsv_min[2], c.hsv_max[0], c.hsv_max[1], c.hsv_max[2],
                100 * q.own, 100 * q.others);
  }
  return 0;
}

void print_result(const PerceptionResult& r) {
  std::printf("status: %s%s%s\n", to_string(r.status), r.message.empty() ? "" : ": ", r.message.c_str());
  std::printf("table tags: %zu (RMS %.2f px), %zu tags in all, %.1f ms\n", r.table_tags.size(), r.table_rms_px,
              r.tags.size(), 1e3 * r.seconds);
  for (const PerceivedObject& o : r.objects) {
    const Eigen::Vector3d& p = o.object.state.pose.position;
    std::printf("  %-11s %-5s (%.4f, %.4f, %.4f) yaw %7.2f deg  confidence %.2f  on %s\n", o.object.name.c_str(),
                stap::to_string(o.object.kind), p.x(), p.y(), p.z(), 180 / M_PI * yaw_of(o.object.state.pose.orientation),
                o.confidence, o.support.empty() ? "-" : o.support.c_str());
  }
  for (const RejectedObject& o : r.rejected) std::printf("  rejected %s: %s\n", o.name.c_str(), o.reason.c_str());
}

int perceive(const CommonOptions& c, const std::string& image_path, const std::string& overlay) {
  Perception perception(load_camera_info(or_default(c.camera, "camera.yaml")),
                        load_perception_config(or_default(c.config, "perception.yaml")));
  const cv::Mat image = read_image(image_path, cv::IMREAD_COLOR);
  const PerceptionResult r = perception.perceive(image);
  print_result(r);
  if (!overlay.empty()) write_image(overlay, draw_overlay(image, r));
  return r.status == PerceptionStatus::kOk ? 0 : 1;
}

int render(const CommonOptions& c, const std::string& task, std::uint64_t seed, const std::string& out, bool clean) {
  const CameraInfo camera = load_camera_info(or_default(c.camera, "camera.yaml"));
  const PerceptionConfig config = load_perception_config(or_default(c.config, "perception.yaml"));
  sim::SceneGenerator generator(sim::load_task(task));
  const sim::GeneratedScene scene = generator.generate(seed);
  const SyntheticCamera synthetic(camera, config);
  const SyntheticView view = synthetic.render(scene.snapshot, clean ? NoiseModel::none() : NoiseModel{}, seed);
  const std::string stem = out + "/" + task + "_seed" + std::to_string(seed);
  write_image(stem + ".png", view.image);
  write_image(stem + "_labels.png", view.labels);
  std::printf("%s.png, %s_labels.png (labels: 1 table", stem.c_str(), stem.c_str());
  for (const ObjectTruth& t : view.objects) {
    if (t.label > 1) std::printf(", %d %s", t.label, t.name.c_str());
  }
  std::printf(", 200 arm)\n");
  Perception perception(view.believed_camera, config);
  const PerceptionResult r = perception.perceive(view.image);
  print_result(r);
  write_image(stem + "_overlay.png", draw_overlay(view.image, r));
  return 0;
}

}  // namespace
}  // namespace stap::perception::tools

int main(int argc, char** argv) {
  using namespace stap::perception::tools;
  stap::cli::Program program("stap_perception", "Camera perception of the cell: calibrate, perceive, render, evaluate.",
                             STAP_THIS_BUILD);
  CommonOptions common;
  auto add_common = [&](stap::cli::Command& cmd) {
    cmd.option("--camera", common.camera, "camera YAML (default: config/perception/camera.yaml)").existing_file();
    cmd.option("--config", common.config, "perception YAML (default: config/perception/perception.yaml)").existing_file();
  };

  std::string image, labels, overlay, task, out;
  std::vector<std::string> label_list;
  stap::cli::Command& calibrate_cmd = program.subcommand("calibrate", "print HSV thresholds from a labelled image");
  calibrate_cmd.option("image", image, "colour image").required().existing_file();
  calibrate_cmd.option("labels", labels, "8-bit label image of the same size").required().existing_file();
  calibrate_cmd.option("--label", label_list, "NAME=VALUE: the box NAME is labelled VALUE (repeatable)").required();
  calibrate_cmd.action([&] { return calibrate(image, labels, label_list); });

  stap::cli::Command& perceive_cmd = program.subcommand("perceive", "run one image through the pipeline");
  perceive_cmd.option("image", image, "colour image of the camera's size").required().existing_file();
  perceive_cmd.option("--overlay", overlay, "write the detections drawn over the image here");
  add_common(perceive_cmd);
  perceive_cmd.action([&] { return perceive(common, image, overlay); });

  std::uint64_t seed = 0;
  bool clean = false;
  stap::cli::Command& render_cmd = program.subcommand("render", "a generated scene through the synthetic camera");
  render_cmd.option("task", task, "task name, e.g. hook_reach_1").required();
  render_cmd.seed(seed, "scene seed");
  render_cmd.out(out, "directory for TASK_seedN.png, _labels.png and _overlay.png");
  render_cmd.flag("--clean", clean, "no noise, exact calibration");
  add_common(render_cmd);
  render_cmd.action([&] { return render(common, task, seed, out.empty() ? "." : out, clean); });

  EvaluateOptions e;
  stap::cli::Command& evaluate_cmd = program.subcommand("evaluate", "accuracy figures on generated scenes of the nine tasks");
  evaluate_cmd.option("--scenes", e.scenes, "scenes (task k mod 9)").range(1, 100000);
  evaluate_cmd.option("--task", e.tasks, "only these tasks (repeatable)");
  evaluate_cmd.seed(e.seed, "first scene seed");
  evaluate_cmd.option("--decimate", e.decimate, "detector.decimate").range(1, 8);
  evaluate_cmd.flag("--no-noise", e.no_noise, "no noise, exact calibration");
  evaluate_cmd.option("--csv", e.csv, "write one row per object here");
  evaluate_cmd.out(e.out, "write overlays of scenes with a miss, an invention or a large error here");
  add_common(evaluate_cmd);
  evaluate_cmd.action([&] {
    e.common = common;
    return evaluate(e);
  });
  return program.run(argc, argv);
}
