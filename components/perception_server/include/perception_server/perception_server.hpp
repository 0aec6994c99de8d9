#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "perception_server/perception_service.hpp"
#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/PerceptionPubSubTypes.h"

namespace perception_server {

/// The cell camera's perception as a component (DESIGN §4). Frames come from an image directory, a video
/// (OpenCV VideoCapture: a file or a V4L2 device) or the image topic rt/stap/<image_topic> (CameraImage);
/// parameters in PerceptionServerConfig. Under its name:
///   perceive     PerceiveRequest → PerceiveReply: one frame through stap_perception (perception_service.hpp
///                says which frame and what each status means); the overlay on request
///   world_state  rt/stap/<name>/world_state, latched PerceptionResult: the last OK perception (every
///                period_s when it is set, otherwise after each OK perceive)
/// Bad frames and bad parameter values are answered with their cause; the server keeps serving.
class PerceptionServer : public stap::dds::Component {
 public:
  explicit PerceptionServer(stap::dds::ComponentOptions options);
  ~PerceptionServer() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_activate() override;
  stap::dds::TransitionResult on_deactivate() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  stap::msg::PerceiveReply perceive(const stap::msg::PerceiveRequest& request);
  /// Applies parameter changes made since the last call. @throws ServiceError FAILED_PRECONDITION naming why.
  void take_parameters();
  void publish_if_ok(const stap::msg::PerceiveReply& reply);
  void periodic_loop();
  void stop_periodic();

  PerceptionServerConfig config_;
  std::mutex serve_mutex_;  ///< the service thread and the periodic loop: parameters, subscription, publishing
  PerceptionServerConfig applied_;
  std::unique_ptr<PerceptionService> service_;
  unsigned long long published_ = 0;

  std::unique_ptr<stap::dds::Publisher<stap::msg::PerceptionResultPubSubType>> world_publisher_;
  std::unique_ptr<stap::dds::Subscription<stap::msg::CameraImagePubSubType>> image_subscription_;
  std::unique_ptr<
      stap::dds::ServiceServer<stap::msg::PerceiveRequestPubSubType, stap::msg::PerceiveReplyPubSubType>>
      perceive_;

  std::mutex periodic_mutex_;
  std::condition_variable periodic_wake_;
  bool periodic_stop_ = false;
  std::thread periodic_;
};

}  // namespace perception_server
