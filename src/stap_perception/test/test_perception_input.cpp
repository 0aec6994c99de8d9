// Bad input: a wrong image size or type, no table tag in view, a bad config.
#include <gtest/gtest.h>

#include "perception_test_helpers.hpp"
#include "stap_core/errors.hpp"

namespace stap::perception {
namespace {

using testing::cell_camera;
using testing::cell_config;

TEST(PerceptionInput, WrongSizeOrTypeIsNamed) {
  const Perception p(cell_camera(), cell_config());
  try {
    p.perceive(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0)));
    FAIL();
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
  EXPECT_THROW(p.perceive(cv::Mat()), InvalidArgumentError);
  EXPECT_THROW(p.perceive(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))), InvalidArgumentError);
}

TEST(PerceptionInput, NoTableTagIsAStatusAndNothingIsReported) {
  const Perception p(cell_camera(), cell_config());
  const PerceptionResult r = p.perceive(cv::Mat(480, 640, CV_8UC3, cv::Scalar(200, 200, 200)));
  EXPECT_EQ(r.status, PerceptionStatus::kNoTableTag);
  EXPECT_NE(r.message.find("no table tag"), std::string::npos);
  EXPECT_TRUE(r.objects.empty());
}

TEST(PerceptionInput, BadConfigsAreNamed) {
  PerceptionConfig c = cell_config();
  c.apriltag.tag.frames.pop_back();
  EXPECT_THROW(validate(c), ConfigError);
  c = cell_config();
  c.mounts.erase(std::remove_if(c.mounts.begin(), c.mounts.end(), [](const TagMount& m) { return m.object == "table"; }),
                 c.mounts.end());
  EXPECT_THROW(validate(c), ConfigError);
  c = cell_config();
  c.apriltag.family = "nonsense";
  EXPECT_THROW(Perception(cell_camera(), c), InvalidArgumentError);
  EXPECT_THROW(load_perception_config("/nonexistent.yaml"), ConfigError);
}

}  // namespace
}  // namespace stap::perception
