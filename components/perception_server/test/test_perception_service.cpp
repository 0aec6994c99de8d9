// The service without DDS: an image directory with a good view, a broken file, a wrong size and a view
// without the table's tags; a camera file with a non-positive focal length; images in requests; the overlay.
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/imgproc.hpp>

#include "perception_server/conversions.hpp"
#include "perception_server/perception_service.hpp"
#include "scenes.hpp"
#include "stap_core/errors.hpp"

namespace perception_server {
namespace {

namespace fs = std::filesystem;
namespace msg = stap::msg;

class PerceptionServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new testing::Scene(testing::render_scene("hook_reach_1", 1)); }
  static void TearDownTestSuite() { delete scene_; }

  void SetUp() override {
    dir_ = testing::fresh_directory("perception_frames");
    cv::imwrite((dir_ / "1_scene.png").string(), scene_->image);
    std::ofstream(dir_ / "2_broken.png") << "truncated";
    cv::Mat small;
    cv::resize(scene_->image, small, cv::Size(320, 240));
    cv::imwrite((dir_ / "3_small.png").string(), small);
    cv::imwrite((dir_ / "4_blank.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)));
    config_.source = "directory";
    config_.image_directory = dir_.string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  void expect_scene(const msg::PerceiveReply& reply) {
    ASSERT_EQ(reply.status().code(), msg::STATUS_OK) << reply.status().message();
    EXPECT_EQ(reply.result().perception_status(), msg::PERCEPTION_STATUS_OK);
    std::vector<std::string> names;
    for (const auto& o : reply.result().world_state().objects()) {
      names.push_back(o.name());
      const Eigen::Vector3d seen(o.position().x(), o.position().y(), o.position().z());
      if (o.name() != "table") {
        EXPECT_LT((seen - testing::position_of(scene_->snapshot, o.name())).norm(), 0.01) << o.name();
      }
    }
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"blue_box", "hook", "rack", "table"}));
  }

  static testing::Scene* scene_;
  fs::path dir_;
  PerceptionServerConfig config_;
};
testing::Scene* PerceptionServiceTest::scene_ = nullptr;

TEST_F(PerceptionServiceTest, ADirectoryOfGoodAndBadFramesIsAnsweredFrameByFrame) {
  PerceptionService service(config_);
  expect_scene(service.perceive({}));

  msg::PerceiveReply reply = service.perceive({});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("cannot read image"), std::string::npos) << reply.status().message();
  EXPECT_NE(reply.status().message().find("2_broken.png"), std::string::npos) << reply.status().message();
  EXPECT_EQ(reply.result().perception_status(), msg::PERCEPTION_STATUS_BAD_INPUT);

  reply = service.perceive({});
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("320x240"), std::string::npos) << reply.status().message();
  EXPECT_NE(reply.status().message().find("640x480"), std::string::npos) << reply.status().message();

  reply = service.perceive({});
  EXPECT_EQ(reply.status().code(), msg::STATUS_FAILED_PRECONDITION);
  EXPECT_NE(reply.status().message().find("no table tag"), std::string::npos) << reply.status().message();
  EXPECT_EQ(reply.result().perception_status(), msg::PERCEPTION_STATUS_NO_TABLE_TAG);
  EXPECT_TRUE(reply.result().world_state().objects().empty()) << "nothing guessed without the table";

  expect_scene(service.perceive({}));  // looped to the first, still serving
}

TEST_F(PerceptionServiceTest, WithoutLoopTheLastFrameEndsTheSource) {
  config_.loop = false;
  PerceptionService service(config_);
  for (int i = 0; i < 4; ++i) service.perceive({});
  const msg::PerceiveReply reply = service.perceive({});
  EXPECT_EQ(reply.status().code(), msg::STATUS_FAILED_PRECONDITION);
  EXPECT_NE(reply.status().message().find("no frame left"), std::string::npos) << reply.status().message();
}

TEST_F(PerceptionServiceTest, RequestsCarryAnImageOrAFileAndAskForTheOverlay) {
  PerceptionService service(config_);
  msg::PerceiveRequest request;
  request.image(to_message(scene_->image, "png", "cam"));
  request.overlay_file((dir_ / "out" / "overlay.png").string());
  msg::PerceiveReply reply = service.perceive(request);
  expect_scene(reply);
  EXPECT_EQ(reply.result().frame(), "request");
  ASSERT_EQ(reply.overlay_file(), request.overlay_file());
  const cv::Mat overlay = cv::imread(reply.overlay_file());
  ASSERT_EQ(overlay.size(), scene_->image.size());
  EXPECT_GT(cv::norm(overlay, scene_->image, cv::NORM_L1), 0.0) << "detections drawn";

  request = {};
  request.image_file((dir_ / "1_scene.png").string());
  expect_scene(service.perceive(request));
  request.image_file((dir_ / "missing.png").string());
  reply = service.perceive(request);
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("missing.png"), std::string::npos) << reply.status().message();

  request.image_file((dir_ / "1_scene.png").string());
  request.overlay_file((dir_ / "1_scene.png" / "overlay.png").string());  // below a file: cannot be written
  reply = service.perceive(request);
  EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reply.status().message().find("cannot write the overlay"), std::string::npos) << reply.status().message();
}

TEST_F(PerceptionServiceTest, ACameraFileWithANonPositiveFocalLengthIsRefusedWithItsCause) {
  std::ifstream in(testing::config_file("camera.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("data: [");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 7, "-");  // fx negative
  const fs::path bad = dir_ / "bad_camera.yaml";
  std::ofstream(bad) << text;

  PerceptionServerConfig bad_config = config_;
  bad_config.camera_file = bad.string();
  const std::string why = check_config(bad_config);
  EXPECT_NE(why.find("focal length"), std::string::npos) << why;
  EXPECT_NE(why.find("bad_camera.yaml"), std::string::npos) << why;

  PerceptionService service(config_);
  EXPECT_THROW(service.update(bad_config), std::invalid_argument);
  expect_scene(service.perceive({}));  // the old camera still serves

  EXPECT_EQ(check_config(config_), "");
  PerceptionServerConfig no_directory;
  no_directory.source = "directory";
  EXPECT_NE(check_config(no_directory).find("image_directory"), std::string::npos);
}

TEST_F(PerceptionServiceTest, TheTopicSourcePerceivesTheLatestImage) {
  config_.source = "topic";
  PerceptionService service(config_);
  msg::PerceiveReply reply = service.perceive({});
  EXPECT_EQ(reply.status().code(), msg::STATUS_FAILED_PRECONDITION);
  EXPECT_NE(reply.status().message().find("rt/stap/camera/image"), std::string::npos) << reply.status().message();
  const auto nothing_yet = service.perceive_next_new();
  ASSERT_TRUE(nothing_yet.has_value());
  EXPECT_EQ(nothing_yet->status().code(), msg::STATUS_FAILED_PRECONDITION);

  msg::CameraImage image = to_message(scene_->image, "bgr8", "cam");
  image.sequence_number(7);
  service.set_topic_image(image);
  ASSERT_TRUE(service.perceive_next_new().has_value());
  EXPECT_FALSE(service.perceive_next_new().has_value()) << "nothing new on the topic";
  reply = service.perceive({});
  expect_scene(reply);
  EXPECT_EQ(reply.result().frame(), "topic:rt/stap/camera/image#7");
}

}  // namespace
}  // namespace perception_server
