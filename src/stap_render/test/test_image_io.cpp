#include "stap_render/image_io.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "stap_core/errors.hpp"

namespace stap::render {
namespace {

namespace fs = std::filesystem;

class WritePng : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("stap_render_io_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static cv::Mat pattern() {
    cv::Mat image(37, 53, CV_8UC3);
    for (int y = 0; y < image.rows; ++y) {
      for (int x = 0; x < image.cols; ++x) image.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 4, y * 6, (x * y) % 256);
    }
    return image;
  }

  fs::path dir_;
};

TEST_F(WritePng, CreatesDirectoriesAndRoundTripsExactly) {
  const fs::path path = dir_ / "a" / "b" / "image.png";
  const cv::Mat image = pattern();
  write_png(path.string(), image);
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.size(), image.size());
  EXPECT_EQ(back.type(), image.type());
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
  // Only the file itself: the temporary was renamed away.
  EXPECT_EQ(std::distance(fs::directory_iterator(path.parent_path()), fs::directory_iterator{}), 1);
}

TEST_F(WritePng, OverwritesAndIgnoresTheExtension) {
  const fs::path path = dir_ / "picture.jpg";
  write_png(path.string(), cv::Mat(5, 5, CV_8UC3, cv::Scalar(1, 2, 3)));
  write_png(path.string(), pattern());
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_EQ(cv::imread(path.string()).size(), pattern().size());
}

TEST_F(WritePng, GrayAndSixteenBitImages) {
  const cv::Mat gray(10, 20, CV_8UC1, cv::Scalar(77));
  const cv::Mat deep(10, 20, CV_16UC1, cv::Scalar(40000));
  write_png((dir_ / "gray.png").string(), gray);
  write_png((dir_ / "deep.png").string(), deep);
  EXPECT_EQ(cv::imread((dir_ / "gray.png").string(), cv::IMREAD_UNCHANGED).type(), CV_8UC1);
  EXPECT_EQ(cv::imread((dir_ / "deep.png").string(), cv::IMREAD_UNCHANGED).at<std::uint16_t>(3, 3), 40000);
}

TEST_F(WritePng, RejectsImagesPngCannotHold) {
  EXPECT_THROW(write_png((dir_ / "empty.png").string(), cv::Mat()), InvalidArgumentError);
  EXPECT_THROW(write_png((dir_ / "float.png").string(), cv::Mat(4, 4, CV_32FC3)), InvalidArgumentError);
  EXPECT_THROW(write_png((dir_ / "two.png").string(), cv::Mat(4, 4, CV_8UC2)), InvalidArgumentError);
  EXPECT_THROW(write_png("", pattern()), InvalidArgumentError);
}

TEST_F(WritePng, UnwritablePathsThrowRenderIoErrorNamingThePath) {
  // A regular file where a directory should be: fails even for root.
  fs::create_directories(dir_);
  const fs::path blocker = dir_ / "not_a_directory";
  std::ofstream(blocker) << "x";
  const std::string path = (blocker / "sub" / "image.png").string();
  try {
    write_png(path, pattern());
    FAIL() << "expected RenderIoError";
  } catch (const RenderIoError& e) {
    EXPECT_NE(std::string(e.what()).find("not_a_directory"), std::string::npos) << e.what();
    EXPECT_NE(e.path().find("not_a_directory"), std::string::npos);
  }
  // The target is an existing directory: the rename fails.
  fs::create_directories(dir_ / "taken.png");
  fs::create_directories(dir_ / "taken.png" / "inside");
  EXPECT_THROW(write_png((dir_ / "taken.png").string(), pattern()), RenderIoError);
  // No temporary left behind.
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

}  // namespace
}  // namespace stap::render
