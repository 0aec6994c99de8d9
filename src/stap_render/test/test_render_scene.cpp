#include "stap_render/render.hpp"

#include <cstdlib>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "render_test_helpers.hpp"
#include "stap_core/errors.hpp"
#include "stap_render/image_io.hpp"
#include "stap_render/projection.hpp"

namespace stap::render {
namespace {

using testing::describe;
using testing::every_kind_scene;
using testing::has_color;
using testing::pixel_at;
using testing::pose_at;

int count_different(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  cv::Mat gray;
  cv::transform(diff, gray, cv::Matx13f(1, 1, 1));
  return cv::countNonZero(gray > 30);
}

TEST(ObjectColor, NamesKindsAndFallback) {
  EXPECT_EQ(object_color("blue_box", ObjectKind::kBox), (Color{40, 95, 225}));
  EXPECT_EQ(object_color("Red_Box", ObjectKind::kBox), (Color{215, 45, 40}));
  EXPECT_EQ(object_color("yellow_box", ObjectKind::kBox), (Color{240, 205, 30}));
  EXPECT_EQ(object_color("cyan_box", ObjectKind::kBox), (Color{20, 195, 215}));
  // The first colour word wins.
  EXPECT_EQ(object_color("red_blue_box", ObjectKind::kBox), object_color("red_box", ObjectKind::kBox));
  // Unnamed colours are stable and differ from the named ones.
  EXPECT_EQ(object_color("salt", ObjectKind::kBox), object_color("salt", ObjectKind::kBox));
  for (const char* named : {"blue", "red", "yellow", "cyan"}) {
    EXPECT_NE(object_color("salt", ObjectKind::kBox), object_color(named, ObjectKind::kBox));
  }
  // Hooks, racks and tables are coloured by kind, whatever their name.
  EXPECT_EQ(object_color("blue_hook", ObjectKind::kHook), object_color("hook", ObjectKind::kHook));
  EXPECT_NE(object_color("rack", ObjectKind::kRack), object_color("hook", ObjectKind::kHook));
  EXPECT_EQ(Color{}.bgr(), cv::Scalar(0, 0, 0));
  EXPECT_EQ((Color{1, 2, 3}).bgr(), cv::Scalar(3, 2, 1));
}

TEST(RenderScene, ImageHasTheDocumentedSize) {
  const WorldSnapshot scene = every_kind_scene();
  const cv::Mat image = render_scene(scene);
  EXPECT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(image.size(), scene_image_size(RenderOptions{}));
  EXPECT_EQ(image.size(), cv::Size(1200, 56 + 680 + 28));

  RenderOptions small;
  small.view_width = 300;
  small.view_height = 280;
  small.header_height = 0;
  small.footer_height = 0;
  small.top_view_scale = 200.0;
  const cv::Mat little = render_scene(scene, small);
  EXPECT_EQ(little.size(), cv::Size(600, 280));
}

TEST(RenderScene, TopViewShowsEachObjectInItsColourAtItsPixel) {
  const WorldSnapshot scene = every_kind_scene();
  const RenderOptions options;
  const cv::Mat image = render_scene(scene, options);
  if (const char* out = std::getenv("STAP_RENDER_TEST_OUT")) write_png(std::string(out) + "/every_kind.png", image);
  const TopViewProjection top(options);
  for (const char* name : {"blue_box", "red_box", "yellow_box", "cyan_box", "rack"}) {
    const SceneObject* object = scene.find_object(name);
    ASSERT_NE(object, nullptr);
    const cv::Point2d p = top.world_to_pixel(object->state.pose.position);
    ASSERT_TRUE(top.viewport().contains(cv::Point(static_cast<int>(p.x), static_cast<int>(p.y))));
    EXPECT_TRUE(has_color(pixel_at(image, p), object_color(name, object->kind)))
        << name << " at pixel (" << p.x << ", " << p.y << ") is " << describe(pixel_at(image, p));
  }
  // The blue box at (0.5, 0.1): this exact pixel, computed by hand from the convention (x up, y left, 450 px/m,
  // (0.3, 0) at the view centre (299.5, 56 + 339.5)).
  const cv::Point2d blue(299.5 - 0.1 * 450.0, 56 + 339.5 - 0.2 * 450.0);
  EXPECT_NEAR(top.world_to_pixel({0.5, 0.1, 0.0}).x, blue.x, 1e-9);
  EXPECT_NEAR(top.world_to_pixel({0.5, 0.1, 0.0}).y, blue.y, 1e-9);
  const cv::Vec3b b = pixel_at(image, blue);
  EXPECT_GT(b[0], b[1] + 40) << describe(b);  // blue channel dominant
  EXPECT_GT(b[0], b[2] + 60) << describe(b);

  // Hook: the handle centre, (−0.01, −0.09) in the hook frame.
  const SceneObject* hook = scene.find_object("hook");
  const cv::Point2d handle = top.world_to_pixel(hook->state.pose.position + Eigen::Vector3d(-0.01, -0.09, 0));
  EXPECT_TRUE(has_color(pixel_at(image, handle), object_color("hook", ObjectKind::kHook)))
      << describe(pixel_at(image, handle));
  // Hook: the head centre (0.18, 0.01) and the empty corner of the bounding box (−0.15, 0.08): the table.
  const cv::Point2d head = top.world_to_pixel(hook->state.pose.position + Eigen::Vector3d(0.18, 0.01, 0));
  EXPECT_TRUE(has_color(pixel_at(image, head), object_color("hook", ObjectKind::kHook)));
  const cv::Point2d corner = top.world_to_pixel(hook->state.pose.position + Eigen::Vector3d(-0.15, 0.08, 0));
  // (Strictly: the zone tint over the table is greyish, and a lightened purple-grey is greyish too.)
  EXPECT_FALSE(has_color(pixel_at(image, corner), object_color("hook", ObjectKind::kHook), 0.4, 1.25, 28.0, 0.0))
      << describe(pixel_at(image, corner));

  // The table, away from everything (x = −0.25, y = 0.35): the table's colour.
  const cv::Point2d table = top.world_to_pixel({-0.25, 0.35, 0.0});
  EXPECT_TRUE(has_color(pixel_at(image, table), object_color("table", ObjectKind::kTable), 0.7, 1.2, 30.0))
      << describe(pixel_at(image, table));
}

TEST(RenderScene, ObliqueViewShowsTheBoxesAndTheRack) {
  const WorldSnapshot scene = every_kind_scene();
  const RenderOptions options;
  const cv::Mat image = render_scene(scene, options);
  const ObliqueProjection oblique(options);
  for (const char* name : {"blue_box", "red_box", "yellow_box", "cyan_box"}) {
    const SceneObject* object = scene.find_object(name);
    const auto p = oblique.project(object->state.pose.position);
    ASSERT_TRUE(p);
    ASSERT_TRUE(oblique.viewport().contains(cv::Point(static_cast<int>(p->pixel.x), static_cast<int>(p->pixel.y))));
    EXPECT_TRUE(has_color(pixel_at(image, p->pixel), object_color(name, object->kind)))
        << name << " is " << describe(pixel_at(image, p->pixel));
  }
  // The rack's top slab, seen from above: its centre is wood.
  const auto rack = oblique.project(scene.find_object("rack")->state.pose.position);
  ASSERT_TRUE(rack);
  EXPECT_TRUE(has_color(pixel_at(image, rack->pixel), object_color("rack", ObjectKind::kRack)))
      << describe(pixel_at(image, rack->pixel));
}

TEST(RenderScene, MovingAnObjectMovesItsPixels) {
  WorldSnapshot scene = every_kind_scene();
  const RenderOptions options;
  const TopViewProjection top(options);
  const Color blue = object_color("blue_box", ObjectKind::kBox);
  const cv::Point2d before = top.world_to_pixel({0.5, 0.1, 0});
  const cv::Point2d after = top.world_to_pixel({0.55, 0.35, 0});
  cv::Mat image = render_scene(scene, options);
  EXPECT_TRUE(has_color(pixel_at(image, before), blue));
  EXPECT_FALSE(has_color(pixel_at(image, after), blue));
  scene.objects[1].state.pose = pose_at(0.55, 0.35, 0.053);
  image = render_scene(scene, options);
  EXPECT_FALSE(has_color(pixel_at(image, before), blue));
  EXPECT_TRUE(has_color(pixel_at(image, after), blue));
}

TEST(RenderScene, TheTableIsDrawnWithoutATableObject) {
  WorldSnapshot scene;
  const RenderOptions options;
  const cv::Mat image = render_scene(scene, options);
  const cv::Point2d p = TopViewProjection(options).world_to_pixel({0.8, 0.4, 0});
  EXPECT_TRUE(has_color(pixel_at(image, p), object_color("table", ObjectKind::kTable), 0.7, 1.2, 30.0));
}

TEST(RenderScene, ArmAndGhostsChangeThePicture) {
  const WorldSnapshot scene = every_kind_scene();
  RenderOptions no_arm;
  no_arm.draw_arm = false;
  const cv::Mat with_arm = render_scene(scene);
  const cv::Mat without_arm = render_scene(scene, no_arm);
  EXPECT_GT(count_different(with_arm, without_arm), 5000);

  RenderOptions ghost;
  ghost.ghost_arm_joints = {{0.6, 0.3, 0.0, -1.8, 0.0, 2.1, 0.6}};
  const cv::Mat with_ghost = render_scene(scene, ghost);
  EXPECT_GT(count_different(with_arm, with_ghost), 2000);
}

TEST(RenderScene, TraceIsDrawnInBothViews) {
  const WorldSnapshot scene = every_kind_scene();
  RenderOptions options;
  options.trace = {{0.45, 0.2, 0.4}, {0.45, 0.2, 0.25}, {0.6, 0.2, 0.25}};
  const cv::Mat image = render_scene(scene, options);
  // The middle of the second segment, in both views.
  const Eigen::Vector3d mid(0.525, 0.2, 0.25);
  const cv::Point2d top = TopViewProjection(options).world_to_pixel(mid);
  const auto oblique = ObliqueProjection(options).project(mid);
  ASSERT_TRUE(oblique);
  EXPECT_TRUE(has_color(pixel_at(image, top), colors::kTrace, 0.8, 1.2, 30.0)) << describe(pixel_at(image, top));
  EXPECT_TRUE(has_color(pixel_at(image, oblique->pixel), colors::kTrace, 0.8, 1.2, 30.0))
      << describe(pixel_at(image, oblique->pixel));
  const cv::Mat plain = render_scene(scene);
  EXPECT_FALSE(has_color(pixel_at(plain, top), colors::kTrace, 0.8, 1.2, 30.0));
}

TEST(RenderScene, BadStatesAreDrawnAndNoted) {
  WorldSnapshot scene = every_kind_scene();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  scene.objects[1].state.pose.position.x() = nan;  // blue_box
  scene.arm_joints[2] = nan;
  scene.end_effector.position.y() = std::numeric_limits<double>::infinity();
  scene.gripper_opening = nan;
  scene.objects.push_back({"mystery_box", ObjectKind::kBox, ObjectState{pose_at(0.6, 0.2, 0.03)}});  // no size
  RenderOptions options;
  options.ghost_arm_joints = {{nan, 0, 0, -2, 0, 2, 0}};
  options.trace = {{nan, 0, 0}, {0.5, 0.0, 0.3}};
  cv::Mat image;
  ASSERT_NO_THROW(image = render_scene(scene, options));
  EXPECT_EQ(image.size(), scene_image_size(options));
  // The blue box is gone from (0.5, 0.1).
  const cv::Point2d p = TopViewProjection(options).world_to_pixel({0.5, 0.1, 0});
  EXPECT_FALSE(has_color(pixel_at(image, p), object_color("blue_box", ObjectKind::kBox)));
  // The footer carries the notes (orange-ish text to the right of the state line): not all white.
  const SceneLayout layout = scene_layout(options);
  const cv::Mat footer = image(layout.footer);
  cv::Mat dark;
  cv::inRange(footer, cv::Scalar(0, 0, 0), cv::Scalar(200, 200, 200), dark);
  EXPECT_GT(cv::countNonZero(dark), 100);
}

TEST(RenderScene, HeaderShowsTitleAndStyledSubtitle) {
  const WorldSnapshot scene = every_kind_scene();
  RenderOptions options;
  options.title = "a title";
  options.subtitle = "FAILED: something went wrong";
  options.subtitle_style = TextStyle::kFailure;
  const cv::Mat failed = render_scene(scene, options);
  const SceneLayout layout = scene_layout(options);
  const cv::Rect subtitle_row(8, 30, 500, layout.header.height - 30);
  EXPECT_GT(testing::count_red(failed, subtitle_row), 100);
  options.subtitle_style = TextStyle::kSuccess;
  const cv::Mat ok = render_scene(scene, options);
  EXPECT_EQ(testing::count_red(ok, subtitle_row), 0);
  EXPECT_GT(testing::count_green(ok, subtitle_row), 100);
}

TEST(RenderScene, RejectsBadOptions) {
  const WorldSnapshot scene = every_kind_scene();
  auto expect_rejected = [&](auto change) {
    RenderOptions options;
    change(options);
    EXPECT_THROW(render_scene(scene, options), InvalidArgumentError);
  };
  expect_rejected([](RenderOptions& o) { o.view_width = 0; });
  expect_rejected([](RenderOptions& o) { o.view_height = -5; });
  expect_rejected([](RenderOptions& o) { o.view_width = 100000; });
  expect_rejected([](RenderOptions& o) { o.header_height = -1; });
  expect_rejected([](RenderOptions& o) { o.footer_height = 5000; });
  expect_rejected([](RenderOptions& o) { o.top_view_scale = 0.0; });
  expect_rejected([](RenderOptions& o) { o.top_view_scale = std::numeric_limits<double>::infinity(); });
  expect_rejected([](RenderOptions& o) { o.top_view_center.x() = std::numeric_limits<double>::quiet_NaN(); });
  expect_rejected([](RenderOptions& o) { o.oblique.eye = o.oblique.target; });
}

TEST(RenderScene, NonAsciiTextDoesNotBreakRendering) {
  RenderOptions options;
  options.title = "pull(blue_box, hook) \xCE\xB8=\xCF\x80/2 \xE2\x80\x94 done";  // θ=π/2 — done
  options.subtitle = std::string(1000, 'x');                                  // far too long: cut with "..."
  EXPECT_NO_THROW(render_scene(every_kind_scene(), options));
}

}  // namespace
}  // namespace stap::render
