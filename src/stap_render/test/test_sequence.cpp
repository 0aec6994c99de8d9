#include "stap_render/sequence.hpp"

#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "render_test_helpers.hpp"
#include "stap_core/errors.hpp"
#include "stap_render/projection.hpp"

namespace stap::render {
namespace {

namespace fs = std::filesystem;
using testing::count_green;
using testing::count_red;
using testing::every_kind_scene;

std::vector<SequenceFrame> four_steps() {
  std::vector<SequenceFrame> frames;
  const char* captions[] = {"1/4 pick(hook)", "2/4 pull(blue_box, hook) a=[0.1, -0.4, 0.0, 0.9]",
                            "3/4 place(hook, table)", "4/4 pick(blue_box)"};
  for (int i = 0; i < 4; ++i) {
    SequenceFrame frame;
    frame.state = every_kind_scene();
    frame.state.objects[1].state.pose.position.x() -= 0.02 * i;
    frame.caption = captions[i];
    frame.success = i < 3;
    if (!frame.success) frame.failure_reason = "no grasp: the fingers closed fully";
    frames.push_back(frame);
  }
  frames[1].trace = {{0.6, 0.1, 0.4}, {0.6, 0.1, 0.03}, {0.45, 0.1, 0.03}};
  return frames;
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("stap_render_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST(RenderSequence, OneImagePerFrameOfTheSceneSize) {
  const auto frames = four_steps();
  const auto images = render_sequence(frames);
  ASSERT_EQ(images.size(), frames.size());
  for (const auto& image : images) {
    EXPECT_EQ(image.size(), scene_image_size(RenderOptions{}));
    EXPECT_EQ(image.type(), CV_8UC3);
  }
  EXPECT_TRUE(render_sequence({}).empty());
}

TEST(RenderSequence, FailedFrameCarriesTheReasonInRed) {
  const auto frames = four_steps();
  const auto images = render_sequence(frames);
  const RenderOptions options;
  const SceneLayout layout = scene_layout(options);
  // The subtitle line of the header, inside the red frame border of failed frames.
  const cv::Rect subtitle(8, 30, 560, layout.header.height - 31);
  EXPECT_GT(count_red(images[3], subtitle), 150) << "the failure reason is written in red";
  EXPECT_EQ(count_red(images[0], subtitle), 0);
  EXPECT_GT(count_green(images[0], subtitle), 50) << "successful steps say so in green";
  // The failed frame has a red border; successful ones do not.
  EXPECT_GT(count_red(images[3], cv::Rect(0, 200, 3, 300)), 800);
  EXPECT_EQ(count_red(images[0], cv::Rect(0, 200, 3, 300)), 0);
  // The caption (title line) is dark text in every frame.
  cv::Mat title_dark;
  cv::inRange(images[1](cv::Rect(8, 4, 400, 24)), cv::Scalar(0, 0, 0), cv::Scalar(90, 90, 90), title_dark);
  EXPECT_GT(cv::countNonZero(title_dark), 150);
}

TEST(RenderSequence, PerFrameTraceIsAddedToTheOptions) {
  auto frames = four_steps();
  const auto images = render_sequence(frames);
  frames[1].trace.clear();
  const auto plain = render_sequence(frames);
  const cv::Point2d p = TopViewProjection(RenderOptions{}).world_to_pixel({0.6, 0.1, 0.2});
  EXPECT_TRUE(testing::has_color(testing::pixel_at(images[1], p), colors::kTrace, 0.8, 1.2, 30.0));
  EXPECT_FALSE(testing::has_color(testing::pixel_at(plain[1], p), colors::kTrace, 0.8, 1.2, 30.0));
}

TEST(ContactSheet, TilesEveryFrame) {
  const auto frames = four_steps();
  const auto images = render_sequence(frames);
  const cv::Mat sheet = render_contact_sheet(frames, images);
  ASSERT_FALSE(sheet.empty());
  EXPECT_EQ(sheet.type(), CV_8UC3);
  // Four frames: 2 × 2 half-size tiles, so wider than one full frame but not twice as wide.
  EXPECT_GT(sheet.cols, images[0].cols);
  EXPECT_LT(sheet.cols, 2 * images[0].cols);
  const cv::Mat one_column = render_contact_sheet(frames, images, 1);
  EXPECT_GT(one_column.rows, 2 * sheet.rows - 100);
  const cv::Mat cropped = render_contact_sheet(frames, images, 2, RenderOptions{}.header_height);
  EXPECT_LT(cropped.rows, sheet.rows);
  EXPECT_GT(count_red(sheet, cv::Rect(0, 0, sheet.cols, sheet.rows)), 1000) << "the failed tile has a red border";

  EXPECT_FALSE(render_contact_sheet({}, {}).empty());
  EXPECT_THROW(render_contact_sheet(frames, {images[0]}), InvalidArgumentError);
  EXPECT_THROW(render_contact_sheet(frames, images, -1), InvalidArgumentError);
  EXPECT_THROW(render_contact_sheet(frames, images, 0, images[0].rows), InvalidArgumentError);
  std::vector<cv::Mat> wrong = images;
  wrong[2] = cv::Mat(10, 10, CV_8UC1);
  EXPECT_THROW(render_contact_sheet(frames, wrong), InvalidArgumentError);
}

using WriteSequence = TempDir;

TEST_F(WriteSequence, WritesNumberedPngsAndAnOverview) {
  const auto frames = four_steps();
  const fs::path out = dir_ / "nested" / "run";
  const auto paths = write_sequence_pngs(frames, out.string(), "hook_reach");
  ASSERT_EQ(paths.size(), frames.size() + 1);
  for (size_t i = 0; i < frames.size(); ++i) {
    const fs::path expected = out / ("hook_reach_0" + std::to_string(i) + ".png");
    EXPECT_EQ(paths[i], expected.string());
    ASSERT_TRUE(fs::exists(expected));
    const cv::Mat back = cv::imread(expected.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(back.empty());
    EXPECT_EQ(back.size(), scene_image_size(RenderOptions{}));
  }
  EXPECT_EQ(paths.back(), (out / "hook_reach_overview.png").string());
  const cv::Mat overview = cv::imread(paths.back(), cv::IMREAD_COLOR);
  ASSERT_FALSE(overview.empty());
  const auto images = render_sequence(frames);
  EXPECT_EQ(overview.size(), render_contact_sheet(frames, images, 0, RenderOptions{}.header_height).size());
  // Nothing else was left in the directory (no temporary files).
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}), 5);
}

TEST_F(WriteSequence, RejectsBadPrefixes) {
  const auto frames = four_steps();
  EXPECT_THROW(write_sequence_pngs(frames, dir_.string(), ""), InvalidArgumentError);
  EXPECT_THROW(write_sequence_pngs(frames, dir_.string(), "a/b"), InvalidArgumentError);
}

}  // namespace
}  // namespace stap::render
