#include "perception_server/perceived_task.hpp"

#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "perception_server/conversions.hpp"
#include "perception_server/perception_service.hpp"
#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_core/geometry.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_interfaces/msg/PerceptionPubSubTypes.h"
#include "stap_perception/box_fit.hpp"
#include "stap_perception/synthetic_camera.hpp"

namespace perception_server {

namespace fs = std::filesystem;
namespace msg = stap::msg;
namespace sp = stap::perception;

using Client = stap::dds::ServiceClient<msg::PerceiveRequestPubSubType, msg::PerceiveReplyPubSubType>;

struct PerceivedTask::Impl {
  PerceivedTaskOptions options;
  std::unique_ptr<Client> client;
  std::unique_ptr<sp::SyntheticCamera> camera;
  mutable std::mutex mutex;
  std::size_t views = 0;
  /// Each object's last perceived state, and the objects a step has moved since (first arguments).
  std::map<std::string, stap::SceneObject> last_seen;
  std::set<std::string> moved;
};

PerceivedTask::PerceivedTask(std::shared_ptr<stap::dds::Participant> participant, stap::TaskSimulator& robot,
                             PerceivedTaskOptions options)
    : robot_(robot), impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  const PerceivedTaskOptions& o = impl_->options;
  impl_->client = std::make_unique<Client>(std::move(participant), o.perception_service + "/perceive");
  if (!impl_->client->wait_for_server(std::chrono::seconds(2))) {
    throw stap::FailedPreconditionError("no perception_server '" + o.perception_service +
                                        "' in the graph (" + o.perception_service + "/perceive does not answer)");
  }
  if (o.synthetic_camera) {
    const fs::path dir = (o.camera_file.empty() || o.perception_file.empty()) ? perception_config_dir() : fs::path();
    impl_->camera = std::make_unique<sp::SyntheticCamera>(
        sp::load_camera_info(o.camera_file.empty() ? (dir / "camera.yaml").string() : o.camera_file),
        sp::load_perception_config(o.perception_file.empty() ? (dir / "perception.yaml").string() : o.perception_file));
  }
  if (!o.view_directory.empty()) fs::create_directories(o.view_directory);
}

PerceivedTask::~PerceivedTask() = default;

std::size_t PerceivedTask::views() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->views;
}

stap::TaskStepOutcome PerceivedTask::execute(const stap::SkeletonStep& step, const stap::ActionVector& action) {
  stap::TaskStepOutcome outcome = robot_.execute(step, action);
  if (!step.arguments.empty()) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->moved.insert(step.arguments.front());
  }
  outcome.state = observe(outcome.state);
  return outcome;
}

stap::WorldSnapshot PerceivedTask::observe(const stap::WorldSnapshot& robot_state) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const PerceivedTaskOptions& o = impl_->options;
  const std::size_t k = impl_->views++;
  const std::string stem = o.view_directory.empty() ? "" : (fs::path(o.view_directory) / o.view_stem).string();
  msg::PerceiveRequest request;
  if (impl_->camera) {
    const sp::NoiseModel noise = o.noise ? sp::NoiseModel{} : sp::NoiseModel::none();
    const sp::SyntheticView view = impl_->camera->render(robot_state, noise, o.seed * 1000 + k);
    request.image(to_message(view.image, "bgr8", impl_->camera->camera().frame_id));
    if (!stem.empty()) cv::imwrite(stem + "_view" + std::to_string(k) + ".png", view.image);
  }
  if (!stem.empty()) request.overlay_file(stem + "_overlay" + std::to_string(k) + ".png");
  const msg::PerceiveReply reply = impl_->client->call(request, {o.timeout, std::chrono::milliseconds(1000)});
  if (reply.status().code() != msg::STATUS_OK) {
    throw stap::FailedPreconditionError("perception (" + o.perception_service + "/perceive, view " +
                                        std::to_string(k) + "): " + reply.status().message());
  }
  const std::vector<stap::SceneObject> seen = sim_server::objects_from_message(reply.result().world_state());
  // The robot's own state; the objects as seen, in the robot's order, the held one as the hand knows it.
  stap::WorldSnapshot out = robot_state;
  out.objects.clear();
  auto find = [](const std::vector<stap::SceneObject>& objects, const std::string& name) -> const stap::SceneObject* {
    for (const stap::SceneObject& object : objects) {
      if (object.name == name) return &object;
    }
    return nullptr;
  };
  for (const stap::SceneObject& known : robot_state.objects) {
    if (known.name == robot_state.held_object) {
      out.objects.push_back(known);
    } else if (const stap::SceneObject* s = find(seen, known.name)) {
      stap::SceneObject o = *s;
      if (o.kind == stap::ObjectKind::kBox && known.kind == stap::ObjectKind::kBox) {
        // The camera knows a box's yaw only modulo its footprint's symmetry; the robot executes primitives in
        // its own frame of the box, so the perceived yaw takes the robot's representative. Without that a
        // grasp planned at offset (x, y) in the perceived frame lands a quarter turn away on the robot.
        const double yaw = sp::equivalent_yaw_nearest(stap::yaw_of(o.state.pose.orientation),
                                                      stap::yaw_of(known.state.pose.orientation), o.state.box_size);
        o.state.pose.orientation = stap::yaw_quaternion(yaw);
      }
      out.objects.push_back(o);
      impl_->last_seen[o.name] = o;
      impl_->moved.erase(o.name);
    } else if (impl_->last_seen.count(known.name) && !impl_->moved.count(known.name)) {
      out.objects.push_back(impl_->last_seen[known.name]);  // hidden now, and nothing has moved it since
    }
  }
  for (const stap::SceneObject& s : seen) {
    if (!find(out.objects, s.name)) out.objects.push_back(s);
  }
  return out;
}

}  // namespace perception_server
