#include "perception_server/perception_service.hpp"

#include <opencv2/imgcodecs.hpp>

#include "perception_server/conversions.hpp"
#include "stap_core/data_directory.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/names.hpp"

namespace perception_server {

namespace fs = std::filesystem;
namespace msg = stap::msg;
namespace sp = stap::perception;

fs::path perception_config_dir() {
  return stap::resolve_data_directory(
      {}, {"perception config", "STAP_PERCEPTION_CONFIG_DIR",
           stap::installed_data_directory(reinterpret_cast<const void*>(&sp::load_camera_info), "stap_perception",
                                          "config"),
           PERCEPTION_SOURCE_CONFIG_DIR});
}

namespace {

std::string or_default(const std::string& file, const char* name) {
  return file.empty() ? (perception_config_dir() / name).string() : file;
}

std::unique_ptr<sp::Perception> load_perception(const PerceptionServerConfig& c) {
  const std::string camera = or_default(c.camera_file, "camera.yaml");
  try {
    return std::make_unique<sp::Perception>(sp::load_camera_info(camera),
                                            sp::load_perception_config(or_default(c.perception_file, "perception.yaml")));
  } catch (const stap::InvalidArgumentError& e) {
    // The camera model's own checks (a non-positive focal length, ...) do not name the file.
    throw stap::InvalidArgumentError("camera file '" + camera + "': " + e.what());
  }
}

std::unique_ptr<ImageSource> open_source(const PerceptionServerConfig& c) {
  if (c.source == "directory") return std::make_unique<DirectorySource>(c.image_directory, c.loop);
  if (c.source == "video") return std::make_unique<VideoSource>(c.video, c.loop);
  return nullptr;  // topic: the component subscribes and hands the images in
}

bool same_files(const PerceptionServerConfig& a, const PerceptionServerConfig& b) {
  return a.camera_file == b.camera_file && a.perception_file == b.perception_file;
}

bool same_source(const PerceptionServerConfig& a, const PerceptionServerConfig& b) {
  return a.source == b.source && a.image_directory == b.image_directory && a.video == b.video &&
         a.image_topic == b.image_topic && a.loop == b.loop;
}

}  // namespace

std::string check_config(const PerceptionServerConfig& config) {
  if (config.source == "directory" && config.image_directory.empty()) return "source directory needs image_directory";
  if (config.source == "video" && config.video.empty()) return "source video needs video";
  if (config.source == "topic") {
    const std::string why = stap::dds::validate_name(config.image_topic);
    if (!why.empty()) return "image_topic '" + config.image_topic + "': " + why;
  }
  try {
    load_perception(config);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

struct PerceptionService::Input {
  cv::Mat bgr;
  std::string frame;
  long long stamp_ns = 0;
  msg::StatusCode error_code = msg::STATUS_OK;
  std::string error;  ///< non-empty: no image, this is why
};

PerceptionService::PerceptionService(const PerceptionServerConfig& config)
    : config_(config), perception_(load_perception(config)), source_(open_source(config)) {}

PerceptionService::~PerceptionService() = default;

void PerceptionService::update(const PerceptionServerConfig& config) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Load everything before replacing anything, so a failure leaves the service as it was.
  auto perception = same_files(config, config_) ? nullptr : load_perception(config);
  auto source = same_source(config, config_) ? nullptr : open_source(config);
  if (perception) perception_ = std::move(perception);
  if (!same_source(config, config_)) {
    source_ = std::move(source);
    topic_image_.reset();
  }
  config_ = config;
}

void PerceptionService::set_topic_image(const msg::CameraImage& image) {
  std::lock_guard<std::mutex> lock(mutex_);
  topic_image_ = image;
  ++topic_received_;
}

std::string PerceptionService::describe() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string camera = perception_->camera().info().camera_name + " " +
                             std::to_string(perception_->camera().width()) + "x" +
                             std::to_string(perception_->camera().height());
  const std::string source = source_ ? source_->describe() : "topic " + stap::dds::topic_name(config_.image_topic);
  return "camera " + camera + ", frames from " + source;
}

PerceptionService::Input PerceptionService::next_frame(bool only_new) {
  Input in;
  if (!source_) {
    const std::string topic = stap::dds::topic_name(config_.image_topic);
    if (!topic_image_) {
      in.error_code = msg::STATUS_FAILED_PRECONDITION;
      in.error = "no image on " + topic + " yet";
      return in;
    }
    if (only_new && topic_taken_ == topic_received_) return in;
    topic_taken_ = topic_received_;
    in.frame = "topic:" + topic + "#" + std::to_string(topic_image_->sequence_number());
    in.stamp_ns = topic_image_->stamp_ns() != 0 ? topic_image_->stamp_ns() : wall_clock_ns();
    try {
      in.bgr = to_bgr(*topic_image_);
    } catch (const std::exception& e) {
      in.error_code = msg::STATUS_INVALID_ARGUMENT;
      in.error = in.frame + ": " + e.what();
    }
    return in;
  }
  try {
    std::optional<Frame> frame = source_->next();
    if (!frame) {
      in.error_code = msg::STATUS_FAILED_PRECONDITION;
      in.error = source_->describe() + " has no frame left";
      return in;
    }
    in.bgr = frame->bgr;
    in.frame = frame->name;
    in.stamp_ns = frame->stamp_ns;
  } catch (const std::exception& e) {
    in.error_code = msg::STATUS_INVALID_ARGUMENT;
    in.error = e.what();
  }
  return in;
}

msg::PerceiveReply PerceptionService::perceive(const msg::PerceiveRequest& request) {
  std::lock_guard<std::mutex> lock(mutex_);
  Input in;
  try {
    if (!request.image().data().empty()) {
      in.frame = "request";
      in.stamp_ns = request.image().stamp_ns() != 0 ? request.image().stamp_ns() : wall_clock_ns();
      in.bgr = to_bgr(request.image());
    } else if (!request.image_file().empty()) {
      in.frame = request.image_file();
      in.stamp_ns = wall_clock_ns();
      in.bgr = read_image_file(request.image_file());
    } else {
      in = next_frame(false);
    }
  } catch (const std::exception& e) {
    in.error_code = msg::STATUS_INVALID_ARGUMENT;
    in.error = e.what();
  }
  return run(std::move(in), request.overlay_file());
}

std::optional<msg::PerceiveReply> PerceptionService::perceive_next_new() {
  std::lock_guard<std::mutex> lock(mutex_);
  Input in = next_frame(true);
  if (in.error.empty() && in.bgr.empty()) return std::nullopt;
  return run(std::move(in), "");
}

msg::PerceiveReply PerceptionService::run(Input in, const std::string& overlay_file) {
  msg::PerceiveReply reply;
  auto refuse = [&](msg::StatusCode code, const std::string& why) {
    reply.status().code(code);
    reply.status().message(why);
    reply.result().perception_status(msg::PERCEPTION_STATUS_BAD_INPUT);
    reply.result().message(why);
    reply.result().frame(in.frame);
    return reply;
  };
  if (!in.error.empty()) return refuse(in.error_code, in.error);
  sp::PerceptionResult result;
  try {
    result = perception_->perceive(in.bgr);  // a wrong size or type: InvalidArgumentError with both sizes
  } catch (const stap::InvalidArgumentError& e) {
    return refuse(msg::STATUS_INVALID_ARGUMENT, (in.frame.empty() ? "" : in.frame + ": ") + e.what());
  }
  reply.result(to_message(result, in.frame, in.stamp_ns));
  if (result.status != sp::PerceptionStatus::kOk) {
    reply.status().code(msg::STATUS_FAILED_PRECONDITION);
    reply.status().message(in.frame + ": " + sp::to_string(result.status) + ": " + result.message);
  }
  if (!overlay_file.empty()) {
    const fs::path parent = fs::path(overlay_file).parent_path();
    std::error_code ignored;
    if (!parent.empty()) fs::create_directories(parent, ignored);
    bool written = false;
    try {
      written = cv::imwrite(overlay_file, sp::draw_overlay(in.bgr, result));
    } catch (const cv::Exception&) {
      written = false;  // e.g. an extension OpenCV has no encoder for
    }
    if (!written) {
      reply.status().code(msg::STATUS_INVALID_ARGUMENT);
      reply.status().message("cannot write the overlay '" + overlay_file + "'");
    } else {
      reply.overlay_file(overlay_file);
    }
  }
  return reply;
}

}  // namespace perception_server
