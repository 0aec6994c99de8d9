// Frames from a directory (name order, other files skipped, a bad file named and passed over, looping) and
// from a video file through VideoCapture.
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/videoio.hpp>

#include "perception_server/image_source.hpp"
#include "scenes.hpp"
#include "stap_core/errors.hpp"

namespace perception_server {
namespace {

namespace fs = std::filesystem;

cv::Mat flat(int value) { return cv::Mat(24, 32, CV_8UC3, cv::Scalar(value, value, value)); }

TEST(DirectorySource, NameOrderSkipsOtherFilesAndPassesOverABadOne) {
  const fs::path dir = testing::fresh_directory("frames");
  cv::imwrite((dir / "b.png").string(), flat(20));
  cv::imwrite((dir / "a.PNG").string(), flat(10));
  std::ofstream(dir / "c.jpg") << "not a jpeg";
  cv::imwrite((dir / "d.bmp").string(), flat(40));
  std::ofstream(dir / "notes.txt") << "ignored";
  DirectorySource source(dir, false);
  ASSERT_EQ(source.files().size(), 4u);
  EXPECT_EQ(source.next()->bgr.at<cv::Vec3b>(0, 0)[0], 10);
  EXPECT_EQ(source.next()->name, (dir / "b.png").string());
  try {
    source.next();
    FAIL() << "read a broken file";
  } catch (const stap::InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("c.jpg"), std::string::npos) << e.what();
  }
  EXPECT_EQ(source.next()->bgr.at<cv::Vec3b>(0, 0)[0], 40) << "the frame after the bad one";
  EXPECT_FALSE(source.next().has_value()) << "no loop: no frame left";

  DirectorySource looping(dir, true);
  for (int i = 0; i < 2; ++i) looping.next();
  EXPECT_THROW(looping.next(), stap::InvalidArgumentError);
  looping.next();
  EXPECT_EQ(looping.next()->bgr.at<cv::Vec3b>(0, 0)[0], 10) << "looped to the first";
  fs::remove_all(dir);
}

TEST(DirectorySource, MissingOrEmptyDirectoriesAreNamed) {
  EXPECT_THROW(DirectorySource("/nonexistent/frames", true), stap::NotFoundError);
  const fs::path dir = testing::fresh_directory("empty");
  std::ofstream(dir / "readme.txt") << "no images";
  try {
    DirectorySource source(dir, true);
    FAIL();
  } catch (const stap::NotFoundError& e) {
    EXPECT_NE(std::string(e.what()).find("no image file"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(VideoSource, ReadsAVideoFileFrameByFrameAndLoops) {
  const fs::path dir = testing::fresh_directory("video");
  const std::string file = (dir / "clip.avi").string();
  {
    // OpenCV's own MJPEG writer: present whatever backends the distribution built.
    cv::VideoWriter writer(file, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(32, 24));
    ASSERT_TRUE(writer.isOpened());
    for (int value : {30, 120, 220}) writer.write(flat(value));
  }
  VideoSource once(file, false);
  std::vector<int> values;
  while (auto frame = once.next()) values.push_back(frame->bgr.at<cv::Vec3b>(12, 16)[0]);
  ASSERT_EQ(values.size(), 3u);
  EXPECT_NEAR(values[0], 30, 6);
  EXPECT_NEAR(values[2], 220, 6);

  VideoSource looping(file, true);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(looping.next().has_value());
  const auto again = looping.next();
  ASSERT_TRUE(again.has_value()) << "a looping video starts over";
  EXPECT_NEAR(again->bgr.at<cv::Vec3b>(12, 16)[0], 30, 6);
  EXPECT_EQ(again->name, "video:" + file + "#0");

  EXPECT_THROW(VideoSource((dir / "missing.avi").string(), false), stap::NotFoundError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace perception_server
