// `stap_perception evaluate`: perception against the simulator's exact state on generated scenes of the nine
// tasks, through the synthetic camera and its noise model.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "stap_perception/perception.hpp"
#include "stap_perception/synthetic_camera.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"

namespace stap::perception::tools {

namespace {

const std::vector<std::string> kTasks{"hook_reach_1",         "hook_reach_2",         "hook_reach_3",
                                      "constrained_packing_1", "constrained_packing_2", "constrained_packing_3",
                                      "rearrangement_push_1",  "rearrangement_push_2",  "rearrangement_push_3"};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double x = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(x);
  return i + 1 < v.size() ? v[i] + (x - i) * (v[i + 1] - v[i]) : v[i];
}

struct Errors {
  std::vector<double> position_mm, yaw_deg;
  void add(double p, double y) {
    position_mm.push_back(p);
    yaw_deg.push_back(y);
  }
  void print(const char* name) const {
    std::printf("%-6s n=%4zu  position error mm: median %.2f  p95 %.2f  max %.2f   yaw error deg: median %.2f  p95 %.2f  max %.2f\n",
                name, position_mm.size(), quantile(position_mm, 0.5), quantile(position_mm, 0.95),
                quantile(position_mm, 1.0), quantile(yaw_deg, 0.5), quantile(yaw_deg, 0.95), quantile(yaw_deg, 1.0));
  }
};

// Resting upright on the table or on the rack (what perception reports); held or tipped boxes are not.
bool resting_upright(const SceneObject& box, const WorldSnapshot& s) {
  if (box.name == s.held_object) return false;
  const Eigen::Vector3d z = box.state.pose.orientation * Eigen::Vector3d::UnitZ();
  if (z.z() < std::cos(0.05)) return false;
  const double h = 0.5 * box.state.box_size.z();
  const double zc = box.state.pose.position.z();
  if (std::abs(zc - h) < 0.005) return true;
  for (const SceneObject& o : s.objects) {
    if (o.kind == ObjectKind::kRack && std::abs(zc - (o.state.pose.position.z() + h)) < 0.005) return true;
  }
  return false;
}

}  // namespace

int evaluate(const EvaluateOptions& o) {
  const CameraInfo camera = load_camera_info(o.common.camera.empty() ? default_config_file("camera.yaml") : o.common.camera);
  PerceptionConfig config =
      load_perception_config(o.common.config.empty() ? default_config_file("perception.yaml") : o.common.config);
  config.apriltag.detector.decimate = o.decimate;
  const SyntheticCamera synthetic(camera, config);
  const NoiseModel noise = o.no_noise ? NoiseModel::none() : NoiseModel{};
  const std::vector<std::string>& tasks = o.tasks.empty() ? kTasks : o.tasks;
  std::vector<sim::SceneGenerator> generators;
  for (const std::string& t : tasks) generators.emplace_back(sim::load_task(t));
  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    csv << "scene,task,seed,object,visible,detected,position_error_mm,yaw_error_deg,confidence,error_x_mm,error_y_mm,"
           "error_z_mm\n";
  }
  if (!o.out.empty()) std::filesystem::create_directories(o.out);

  Errors boxes, hooks, racks;
  int box_visible = 0, box_missed = 0, box_invented = 0, box_rejected = 0, box_partial_reported = 0, box_not_resting = 0;
  int tags_eligible = 0, tags_detected = 0, status_failures = 0;
  double seconds = 0.0, min_detected_edge = 1e9;
  for (int i = 0; i < o.scenes; ++i) {
    const std::size_t k = static_cast<std::size_t>(i) % tasks.size();
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(i) / tasks.size();
    sim::GeneratedScene scene;
    try {
      scene = generators[k].generate(seed);
    } catch (const sim::SceneGenerationError& e) {
      std::fprintf(stderr, "scene %d (%s seed %llu) not generated: %s\n", i, tasks[k].c_str(),
                   static_cast<unsigned long long>(seed), e.what());
      continue;
    }
    const WorldSnapshot& s = scene.snapshot;
    const SyntheticView view = synthetic.render(s, noise, o.seed * 1000003ull + i);
    const Perception perception(view.believed_camera, config);
    const PerceptionResult r = perception.perceive(view.image);
    seconds += r.seconds;
    bool notable = false;
    if (r.status != PerceptionStatus::kOk) {
      ++status_failures;
      notable = true;
      std::fprintf(stderr, "scene %d (%s seed %llu): %s\n", i, tasks[k].c_str(), static_cast<unsigned long long>(seed),
                   r.message.c_str());
    }
    for (const TagTruth& t : view.tags) {
      if (!t.inside_image || t.visible_fraction < 0.99 || t.min_edge_px < 20.0) continue;
      ++tags_eligible;
      const bool found = std::any_of(r.tags.begin(), r.tags.end(), [&](const TagDetection& d) { return d.id == t.id; });
      tags_detected += found;
      if (found) min_detected_edge = std::min(min_detected_edge, t.min_edge_px);
      if (!found) {
        notable = true;
        std::fprintf(stderr, "scene %d: tag %d (%.1f px) not detected\n", i, t.id, t.min_edge_px);
      }
    }
    for (const PerceivedObject& p : r.objects) {
      if (p.object.kind == ObjectKind::kBox && !s.find_object(p.object.name)) {
        ++box_invented;
        notable = true;
      }
    }
    for (std::size_t j = 0; j < s.objects.size(); ++j) {
      const SceneObject& truth = s.objects[j];
      if (truth.kind == ObjectKind::kTable) continue;
      const ObjectTruth& vis = view.objects[j];
      const PerceivedObject* seen = r.find(truth.name);
      double pos_mm = NAN, yaw_deg = NAN;
      Eigen::Vector3d error_mm = Eigen::Vector3d::Constant(NAN);
      if (seen) {
        error_mm = 1e3 * (seen->object.state.pose.position - truth.state.pose.position);
        pos_mm = error_mm.norm();
        if (truth.kind == ObjectKind::kBox) {
          const double d = yaw_of(seen->object.state.pose.orientation) - yaw_of(truth.state.pose.orientation);
          yaw_deg = 180 / M_PI * std::abs(symmetric_yaw(d, truth.state.box_size));
        } else {
          yaw_deg = 180 / M_PI * rotation_angle_between(seen->object.state.pose.orientation, truth.state.pose.orientation);
        }
      }
      if (truth.kind == ObjectKind::kBox) {
        const bool upright = resting_upright(truth, s);
        if (!upright) ++box_not_resting;
        if (vis.visible_fraction() >= 0.7 && upright) {
          ++box_visible;
          if (!seen) {
            ++box_missed;
            notable = true;
            std::string reason;
            for (const RejectedObject& x : r.rejected) {
              if (x.name == truth.name) reason = ", rejected: " + x.reason;
            }
            box_rejected += !reason.empty();
            std::fprintf(stderr, "scene %d (%s seed %llu): %s missed (%.0f %% visible)%s\n", i, tasks[k].c_str(),
                         static_cast<unsigned long long>(seed), truth.name.c_str(), 100 * vis.visible_fraction(),
                         reason.c_str());
          } else {
            boxes.add(pos_mm, yaw_deg);
            if (pos_mm > 8.0) notable = true;
          }
        } else if (seen) {
          ++box_partial_reported;
        }
      } else if (seen && truth.name != s.held_object) {
        (truth.kind == ObjectKind::kHook ? hooks : racks).add(pos_mm, yaw_deg);
        if (pos_mm > 3.0) notable = true;
      }
      if (csv) {
        csv << i << "," << tasks[k] << "," << seed << "," << truth.name << "," << vis.visible_fraction() << ","
            << (seen ? 1 : 0) << "," << pos_mm << "," << yaw_deg << "," << (seen ? seen->confidence : 0.0) << ","
            << error_mm.x() << "," << error_mm.y() << "," << error_mm.z() << "\n";
      }
    }
    if (notable && !o.out.empty()) {
      cv::imwrite(o.out + "/scene" + std::to_string(i) + "_" + tasks[k] + ".png", draw_overlay(view.image, r));
    }
  }
  std::printf("stap_perception evaluate: %d scenes of %zu tasks, %s, decimate %.0f, 640x480 camera %s\n", o.scenes,
              tasks.size(), o.no_noise ? "no noise" : "noise model (sigma 3, blur 1 px, +-20 % exposure, JPEG 90, calibration 1 % / 5 mm / 0.5 deg)",
              o.decimate, camera.camera_name.c_str());
  boxes.print("boxes");
  hooks.print("hook");
  racks.print("rack");
  std::printf("boxes >= 70 %% visible and resting upright: %d, missed %d (of them rejected %d), invented %d; "
              "reported while < 70 %% visible: %d; not resting upright in the scene: %d\n",
              box_visible, box_missed, box_rejected, box_invented, box_partial_reported, box_not_resting);
  std::printf("tags fully visible and >= 20 px: %d, detected %d (smallest detected %.1f px); frames without the table: %d\n",
              tags_eligible, tags_detected, min_detected_edge, status_failures);
  std::printf("perception time: mean %.1f ms per frame\n", 1e3 * seconds / std::max(1, o.scenes));
  return 0;
}

}  // namespace stap::perception::tools
