#include "perception_server/perception_server.hpp"

#include "stap_dds/component_registry.hpp"
#include "stap_dds/names.hpp"
#include "stap_dds/service_status.hpp"

namespace perception_server {

namespace msg = stap::msg;
using stap::dds::TransitionResult;

namespace {

bool same(const PerceptionServerConfig& a, const PerceptionServerConfig& b) {
  return a.camera_file == b.camera_file && a.perception_file == b.perception_file && a.source == b.source &&
         a.image_directory == b.image_directory && a.video == b.video && a.image_topic == b.image_topic &&
         a.loop == b.loop && a.period_s == b.period_s;
}

}  // namespace

PerceptionServer::PerceptionServer(stap::dds::ComponentOptions options)
    : stap::dds::Component("perception_server::PerceptionServer", std::move(options)) {
  // A camera file with a non-positive focal length (or any file that does not load) is refused at
  // set_parameters with the cause, and the server keeps the files it has.
  declare_parameters(&config_, stap::dds::ParameterSet::Validator<PerceptionServerConfig>(check_config));
}

PerceptionServer::~PerceptionServer() { shut_down(); }

TransitionResult PerceptionServer::on_configure() {
  const PerceptionServerConfig config = parameters_copy(config_);
  try {
    service_ = std::make_unique<PerceptionService>(config);
  } catch (const std::exception& e) {
    return TransitionResult::failure(e.what());
  }
  applied_ = config;
  world_publisher_ = std::make_unique<stap::dds::Publisher<msg::PerceptionResultPubSubType>>(
      participant(), stap::dds::topic_name(name() + "/world_state"), stap::dds::QosPreset::kLatchedState);
  if (config.source == "topic") {
    image_subscription_ = std::make_unique<stap::dds::Subscription<msg::CameraImagePubSubType>>(
        participant(), stap::dds::topic_name(config.image_topic), stap::dds::QosPreset::kEvents,
        [this](const msg::CameraImage& image) { service_->set_topic_image(image); });
  }
  perceive_ = create_service<msg::PerceiveRequestPubSubType, msg::PerceiveReplyPubSubType>(
      name() + "/perceive", [this](const msg::PerceiveRequest& r) { return perceive(r); });
  log("perception: " + service_->describe());
  return TransitionResult::ok();
}

TransitionResult PerceptionServer::on_activate() {
  {
    std::lock_guard<std::mutex> lock(periodic_mutex_);
    periodic_stop_ = false;
  }
  periodic_ = std::thread([this] { periodic_loop(); });
  return TransitionResult::ok();
}

TransitionResult PerceptionServer::on_deactivate() {
  stop_periodic();
  return TransitionResult::ok();
}

TransitionResult PerceptionServer::on_cleanup() {
  stop_periodic();
  perceive_.reset();
  image_subscription_.reset();
  world_publisher_.reset();
  service_.reset();
  return TransitionResult::ok();
}

void PerceptionServer::stop_periodic() {
  {
    std::lock_guard<std::mutex> lock(periodic_mutex_);
    periodic_stop_ = true;
  }
  periodic_wake_.notify_all();
  if (periodic_.joinable()) periodic_.join();
}

void PerceptionServer::take_parameters() {
  const PerceptionServerConfig config = parameters_copy(config_);
  if (same(config, applied_)) return;
  try {
    service_->update(config);
  } catch (const std::exception& e) {
    throw stap::dds::ServiceError(msg::STATUS_FAILED_PRECONDITION, std::string("new parameters: ") + e.what());
  }
  if (config.source != applied_.source || config.image_topic != applied_.image_topic) {
    image_subscription_.reset();
    if (config.source == "topic") {
      image_subscription_ = std::make_unique<stap::dds::Subscription<msg::CameraImagePubSubType>>(
          participant(), stap::dds::topic_name(config.image_topic), stap::dds::QosPreset::kEvents,
          [this](const msg::CameraImage& image) { service_->set_topic_image(image); });
    }
  }
  applied_ = config;
  log("perception: " + service_->describe());
}

void PerceptionServer::publish_if_ok(const msg::PerceiveReply& reply) {
  if (reply.status().code() != msg::STATUS_OK) return;
  msg::PerceptionResult result = reply.result();
  result.world_state().sequence_number(++published_);
  world_publisher_->publish(result);
}

msg::PerceiveReply PerceptionServer::perceive(const msg::PerceiveRequest& request) {
  std::lock_guard<std::mutex> lock(serve_mutex_);
  take_parameters();
  msg::PerceiveReply reply = service_->perceive(request);
  publish_if_ok(reply);
  if (reply.status().code() != msg::STATUS_OK) log("perceive: " + reply.status().message());
  return reply;
}

void PerceptionServer::periodic_loop() {
  std::unique_lock<std::mutex> lock(periodic_mutex_);
  while (!periodic_stop_) {
    const double period = parameters_copy(config_).period_s;
    // With period_s 0 the loop only watches for it to be set.
    periodic_wake_.wait_for(lock, std::chrono::duration<double>(period > 0 ? period : 0.25),
                            [this] { return periodic_stop_; });
    if (periodic_stop_ || period <= 0) continue;
    lock.unlock();
    try {
      std::lock_guard<std::mutex> serve(serve_mutex_);
      take_parameters();
      if (auto reply = service_->perceive_next_new()) publish_if_ok(*reply);
    } catch (const std::exception& e) {
      log(std::string("periodic perception: ") + e.what());
    }
    lock.lock();
  }
}

}  // namespace perception_server

STAP_REGISTER_COMPONENT(perception_server::PerceptionServer, "perception_server::PerceptionServer", "perception")
