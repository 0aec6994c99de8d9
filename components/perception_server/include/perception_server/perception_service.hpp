#pragma once

/// @file
/// What perception_server does, without DDS: load the camera and the cell's perception files, take a frame
/// (the request's image, a named file, or the next of the source), run it through stap_perception and answer
/// with the result, a status that names any cause of failure, and the overlay on request. Tests call it
/// in-process; the component binds it to DDS and publishes the OK results.
///
/// Answers (never a throw for a bad frame: the server keeps serving):
///   OK                   perceived; result.world_state holds what was seen
///   INVALID_ARGUMENT     a bad image: unreadable, wrong size, unknown encoding, inconsistent raw frame, or an
///                        overlay file that cannot be written (result.perception_status BAD_INPUT)
///   FAILED_PRECONDITION  no table tag in view or a bad table fit (result says which), or no frame to take
///                        (the directory or video has no frame left, nothing on the image topic yet)

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "perception_server/image_source.hpp"
#include "stap_core/config.hpp"
#include "stap_interfaces/msg/Perception.h"
#include "stap_perception/perception.hpp"

namespace perception_server {

struct PerceptionServerConfig {
  std::string camera_file;       ///< "" = camera.yaml of perception_config_dir()
  std::string perception_file;   ///< "" = perception.yaml there
  std::string source = "topic";  ///< where frames come from: directory, video or topic
  std::string image_directory;   ///< source directory
  std::string video;             ///< source video: a file, a device (/dev/video0) or a camera index ("0")
  std::string image_topic = "camera/image";  ///< source topic: rt/stap/<image_topic> (CameraImage)
  bool loop = true;              ///< directory and video files start over after their last frame
  double period_s = 0.0;         ///< > 0: perceive the next frame this often and publish it; 0: on request only

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Choices;
    using stap::config::Range;
    a.field("camera_file", camera_file, "camera YAML (ROS camera_info fields); empty: the installed camera.yaml");
    a.field("perception_file", perception_file, "tags, mounts, box colours; empty: the installed perception.yaml");
    a.field("source", source, "frames from an image directory, a video or the image topic",
            Choices{"directory", "video", "topic"});
    a.field("image_directory", image_directory, "source directory: its image files in name order");
    a.field("video", video, "source video: a file, a V4L2 device or a camera index");
    a.field("image_topic", image_topic, "source topic (rt/stap/<image_topic>, CameraImage)");
    a.field("loop", loop, "start a directory or video file over after its last frame");
    a.field("period_s", period_s, "perceive and publish the next frame this often; 0: on request only",
            Range{0.0, 3600.0});
  }
};

/// STAP_PERCEPTION_CONFIG_DIR, then the installed share/stap_perception/config, then the source tree's.
std::filesystem::path perception_config_dir();

/// The camera and perception files of `config` loaded and checked ("" when fine, otherwise the file and the
/// cause: unreadable, bad YAML, a non-positive focal length, an unknown tag family, ...), and the source's
/// own parameter given. The parameter validator.
std::string check_config(const PerceptionServerConfig& config);

class PerceptionService {
 public:
  /// Loads the files and opens the source. @throws stap::ConfigError, stap::InvalidArgumentError or
  /// stap::NotFoundError naming the file and the cause.
  explicit PerceptionService(const PerceptionServerConfig& config);
  ~PerceptionService();

  /// Takes parameter changes: reloads the files and reopens the source when theirs changed (the source keeps
  /// its place otherwise). @throws as the constructor; the service is unchanged then.
  void update(const PerceptionServerConfig& config);

  /// Keeps the latest image of the topic (source topic); decoded when perceived.
  void set_topic_image(const stap::msg::CameraImage& image);

  /// One request (see the file comment).
  stap::msg::PerceiveReply perceive(const stap::msg::PerceiveRequest& request);
  /// The source's next frame (the periodic loop); std::nullopt when the topic has nothing new.
  std::optional<stap::msg::PerceiveReply> perceive_next_new();

  std::string describe() const;

 private:
  struct Input;
  stap::msg::PerceiveReply run(Input input, const std::string& overlay_file);
  Input next_frame(bool only_new);

  mutable std::mutex mutex_;
  PerceptionServerConfig config_;
  std::unique_ptr<stap::perception::Perception> perception_;
  std::unique_ptr<ImageSource> source_;
  std::optional<stap::msg::CameraImage> topic_image_;
  unsigned long long topic_received_ = 0;  ///< images the topic delivered
  unsigned long long topic_taken_ = 0;     ///< topic_received_ when the last one was perceived
};

}  // namespace perception_server
