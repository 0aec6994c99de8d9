// perception_server over DDS, in-process: perceive from an image directory, the latched world_state, bad
// frames and a bad camera file answered with their cause while it keeps serving, the image topic, and
// periodic perception. Domains 132-135 belong to this file.
#include <gtest/gtest.h>

#include <fstream>

#include "perception_server/conversions.hpp"
#include "perception_server/perception_server.hpp"
#include "scenes.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/testing.hpp"

namespace perception_server {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace msg = stap::msg;
using Client = stap::dds::ServiceClient<msg::PerceiveRequestPubSubType, msg::PerceiveReplyPubSubType>;
using WorldReader = stap::dds::Subscription<msg::PerceptionResultPubSubType>;

class PerceptionServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new testing::Scene(testing::render_scene("hook_reach_1", 1)); }
  static void TearDownTestSuite() { delete scene_; }
  void SetUp() override {
    dir_ = testing::fresh_directory("perception_server");
    cv::imwrite((dir_ / "1_scene.png").string(), scene_->image);
    std::ofstream(dir_ / "2_broken.png") << "truncated";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::unique_ptr<PerceptionServer> start(int domain, std::vector<std::pair<std::string, YAML::Node>> parameters) {
    auto server = stap::dds::testing::make_component<PerceptionServer>("perception", domain);
    server->set_parameters(parameters);
    server->bring_up();
    return server;
  }

  static testing::Scene* scene_;
  fs::path dir_;
};
testing::Scene* PerceptionServerTest::scene_ = nullptr;

TEST_F(PerceptionServerTest, PerceivesADirectoryPublishesLatchedAndKeepsServingAfterBadInput) {
  auto server = start(132, {{"source", YAML::Node("directory")}, {"image_directory", YAML::Node(dir_.string())}});
  auto client_participant = stap::dds::testing::client_participant(132);
  Client client(client_participant, "perception/perceive");

  msg::PerceiveRequest request;
  request.overlay_file((dir_ / "overlay.png").string());
  msg::PerceiveReply reply = client.call(request, {30s, 1s});
  ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
  EXPECT_EQ(reply.result().world_state().objects().size(), scene_->snapshot.objects.size());
  EXPECT_TRUE(fs::exists(dir_ / "overlay.png"));

  reply = client.call({}, {30s, 1s});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("2_broken.png"), std::string::npos) << reply.status().message();

  // A camera file with a non-positive focal length is refused with the cause; the server keeps its camera.
  const fs::path bad = dir_ / "bad_camera.yaml";
  std::ofstream(bad) << "image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [0, 0, 319.5, "
                        "0, 600, 239.5, 0, 0, 1]}\n";
  try {
    server->set_parameters({{"camera_file", YAML::Node(bad.string())}});
    FAIL() << "a camera with fx 0 was accepted";
  } catch (const stap::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("focal length"), std::string::npos) << e.what();
  }
  reply = client.call({}, {30s, 1s});  // looped to the scene
  EXPECT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();

  // Only OK results are latched: a late reader gets the last one.
  WorldReader late(client_participant, "rt/stap/perception/world_state", stap::dds::QosPreset::kLatchedState);
  ASSERT_TRUE(late.wait_for_samples(1, 10s));
  EXPECT_EQ(late.latest()->perception_status(), msg::PERCEPTION_STATUS_OK);
  EXPECT_EQ(late.latest()->world_state().sequence_number(), 2u);
  EXPECT_EQ(late.latest()->frame(), (dir_ / "1_scene.png").string());
  server->shut_down();
}

TEST_F(PerceptionServerTest, ImagesFromTheTopicArePerceivedPeriodically) {
  auto server = start(133, {{"source", YAML::Node("topic")}, {"period_s", YAML::Node(0.1)}});
  auto client_participant = stap::dds::testing::client_participant(133);
  stap::dds::Publisher<msg::CameraImagePubSubType> camera(client_participant, "rt/stap/camera/image",
                                                          stap::dds::QosPreset::kEvents);
  WorldReader world(client_participant, "rt/stap/perception/world_state", stap::dds::QosPreset::kLatchedState);
  ASSERT_TRUE(camera.wait_for_subscribers(1, 10s));
  msg::CameraImage image = to_message(scene_->image, "jpeg", "camera_optical_frame");
  image.sequence_number(5);
  ASSERT_TRUE(camera.publish(image));
  ASSERT_TRUE(world.wait_for_samples(1, 20s)) << "no perception of the published image";
  EXPECT_EQ(world.latest()->frame(), "topic:rt/stap/camera/image#5");
  EXPECT_EQ(world.latest()->world_state().objects().size(), scene_->snapshot.objects.size());
  std::this_thread::sleep_for(400ms);
  EXPECT_EQ(world.received(), 1u) << "the same image is not perceived twice";

  // A frame that is not an image is named in the perceive reply.
  Client client(client_participant, "perception/perceive");
  image.data({1, 2, 3});
  image.sequence_number(6);
  ASSERT_TRUE(camera.publish(image));
  msg::PerceiveReply reply;
  for (int i = 0; i < 50 && reply.result().frame() != "topic:rt/stap/camera/image#6"; ++i) {
    std::this_thread::sleep_for(50ms);
    reply = client.call({}, {30s, 1s});
  }
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("#6"), std::string::npos) << reply.status().message();
  server->shut_down();
}

TEST_F(PerceptionServerTest, AMissingImageDirectoryFailsConfigureWithItsName) {
  auto server = stap::dds::testing::make_component<PerceptionServer>("perception", 134);
  server->set_parameters({{"source", YAML::Node("directory")}, {"image_directory", YAML::Node("/nonexistent/frames")}});
  const auto result = server->change_state(msg::TRANSITION_CONFIGURE);
  EXPECT_FALSE(result.success);
  EXPECT_NE(result.message.find("/nonexistent/frames"), std::string::npos) << result.message;
  server->shut_down();
}

}  // namespace
}  // namespace perception_server
