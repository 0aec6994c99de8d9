// CameraImage ↔ cv::Mat in every encoding, bad frames named, and a perception result as a message.
#include <gtest/gtest.h>

#include "perception_server/conversions.hpp"
#include "scenes.hpp"
#include "stap_core/errors.hpp"

namespace perception_server {
namespace {

namespace msg = stap::msg;

cv::Mat gradient() {
  cv::Mat bgr(6, 8, CV_8UC3);
  for (int r = 0; r < bgr.rows; ++r) {
    for (int c = 0; c < bgr.cols; ++c) bgr.at<cv::Vec3b>(r, c) = cv::Vec3b(10 * c, 20 * r, 5 * (r + c));
  }
  return bgr;
}

std::string error_of(const msg::CameraImage& image) {
  try {
    to_bgr(image);
  } catch (const stap::InvalidArgumentError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Conversions, ImagesRoundTripInEveryEncoding) {
  const cv::Mat bgr = gradient();
  for (const char* encoding : {"bgr8", "png"}) {
    const cv::Mat back = to_bgr(to_message(bgr, encoding, "cam"));
    EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0.0) << encoding;
  }
  EXPECT_LE(cv::norm(to_bgr(to_message(bgr, "jpeg", "cam")), bgr, cv::NORM_L1) / bgr.total(), 30.0);

  msg::CameraImage rgb = to_message(bgr, "bgr8", "cam");
  rgb.encoding("rgb8");
  EXPECT_EQ(to_bgr(rgb).at<cv::Vec3b>(2, 3), (cv::Vec3b(bgr.at<cv::Vec3b>(2, 3)[2], 40, bgr.at<cv::Vec3b>(2, 3)[0])));
  msg::CameraImage mono;
  mono.encoding("mono8");
  mono.width(4);
  mono.height(2);
  mono.step(5);  // padded rows
  mono.data({1, 2, 3, 4, 0, 5, 6, 7, 8, 0});
  EXPECT_EQ(to_bgr(mono).at<cv::Vec3b>(1, 3), cv::Vec3b(8, 8, 8));
}

TEST(Conversions, BadFramesAreNamed) {
  msg::CameraImage image = to_message(gradient(), "bgr8", "cam");
  image.encoding("yuv422");
  EXPECT_NE(error_of(image).find("'yuv422'"), std::string::npos) << error_of(image);
  image.encoding("bgr8");
  image.data().pop_back();
  EXPECT_NE(error_of(image).find("step x height"), std::string::npos) << error_of(image);
  image = to_message(gradient(), "bgr8", "cam");
  image.step(10);
  EXPECT_NE(error_of(image).find("below width"), std::string::npos) << error_of(image);
  image.data({});
  EXPECT_NE(error_of(image).find("empty"), std::string::npos);
  image.encoding("jpeg");
  image.data({0xff, 0xd8, 1, 2, 3});
  EXPECT_NE(error_of(image).find("cannot read"), std::string::npos) << error_of(image);
}

TEST(Conversions, AResultCarriesTheWorldStateAndTheEvidenceInOneOrder) {
  using namespace stap::perception;
  const testing::Scene scene = testing::render_scene("hook_reach_1", 1);
  const Perception perception(load_camera_info(testing::config_file("camera.yaml")),
                              load_perception_config(testing::config_file("perception.yaml")));
  const PerceptionResult result = perception.perceive(scene.image);
  ASSERT_EQ(result.status, PerceptionStatus::kOk) << result.message;
  const msg::PerceptionResult m = to_message(result, "frame.png", 42);
  EXPECT_EQ(m.perception_status(), msg::PERCEPTION_STATUS_OK);
  EXPECT_EQ(m.frame(), "frame.png");
  EXPECT_EQ(m.world_state().stamp_ns(), 42);
  ASSERT_EQ(m.world_state().objects().size(), result.objects.size());
  ASSERT_EQ(m.objects().size(), result.objects.size());
  for (std::size_t i = 0; i < result.objects.size(); ++i) {
    const auto& o = result.objects[i];
    EXPECT_EQ(m.world_state().objects()[i].name(), o.object.name);
    EXPECT_EQ(m.objects()[i].name(), o.object.name);
    EXPECT_DOUBLE_EQ(m.world_state().objects()[i].position().x(), o.object.state.pose.position.x());
    EXPECT_DOUBLE_EQ(m.objects()[i].confidence(), o.confidence);
    EXPECT_EQ(m.objects()[i].evidence().outline().size(), o.evidence.outline.size());
  }
  EXPECT_EQ(m.table_tags().size(), result.table_tags.size());
  EXPECT_EQ(m.tags_detected(), result.tags.size());
  EXPECT_EQ(m.world_state().end_effector().kind(), "end_effector");
}

}  // namespace
}  // namespace perception_server
