#include "stap_render/projection.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "stap_core/errors.hpp"

namespace stap::render {
namespace {

TEST(SceneLayout, BandsTileTheImage) {
  RenderOptions options;
  const SceneLayout layout = scene_layout(options);
  EXPECT_EQ(layout.image, cv::Size(2 * options.view_width,
                                   options.header_height + options.view_height + options.footer_height));
  EXPECT_EQ(scene_image_size(options), layout.image);
  EXPECT_EQ(layout.header, cv::Rect(0, 0, layout.image.width, options.header_height));
  EXPECT_EQ(layout.top_view, cv::Rect(0, options.header_height, options.view_width, options.view_height));
  EXPECT_EQ(layout.oblique_view,
            cv::Rect(options.view_width, options.header_height, options.view_width, options.view_height));
  EXPECT_EQ(layout.footer.y + layout.footer.height, layout.image.height);

  options.view_width = 320;
  options.view_height = 200;
  options.header_height = 0;
  options.footer_height = 10;
  EXPECT_EQ(scene_image_size(options), cv::Size(640, 210));
}

TEST(TopViewProjection, CentreScaleAndAxes) {
  RenderOptions options;
  const TopViewProjection top(options);
  const cv::Rect view = scene_layout(options).top_view;
  EXPECT_EQ(top.viewport(), view);
  const cv::Point2d centre = top.world_to_pixel(options.top_view_center);
  EXPECT_NEAR(centre.x, view.x + (view.width - 1) / 2.0, 1e-12);
  EXPECT_NEAR(centre.y, view.y + (view.height - 1) / 2.0, 1e-12);

  // +x goes up the image, +y to the left, at top_view_scale pixels per metre; z does not matter.
  const cv::Point2d up = top.world_to_pixel(options.top_view_center + Eigen::Vector3d(0.1, 0, 0));
  EXPECT_NEAR(up.x, centre.x, 1e-9);
  EXPECT_NEAR(up.y, centre.y - 0.1 * options.top_view_scale, 1e-9);
  const cv::Point2d left = top.world_to_pixel(options.top_view_center + Eigen::Vector3d(0, 0.1, 0.7));
  EXPECT_NEAR(left.x, centre.x - 0.1 * options.top_view_scale, 1e-9);
  EXPECT_NEAR(left.y, centre.y, 1e-9);
  EXPECT_DOUBLE_EQ(top.pixels_per_metre({0.5, 0.1, 0.3}), options.top_view_scale);
  EXPECT_TRUE(top.toward_camera({0.1, 0.2, 0.3}).isApprox(Eigen::Vector3d::UnitZ()));

  // Depth is −z: higher points are nearer the camera.
  const auto low = top.project({0.5, 0.0, 0.0});
  const auto high = top.project({0.5, 0.0, 0.3});
  ASSERT_TRUE(low && high);
  EXPECT_LT(high->depth, low->depth);
}

TEST(TopViewProjection, RoundTripWorldPixelWorld) {
  RenderOptions options;
  options.top_view_scale = 377.5;
  options.top_view_center = Eigen::Vector3d(0.25, -0.05, 0.0);
  const TopViewProjection top(options);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.5, 0.1, 0.05), Eigen::Vector3d(-0.3, 0.45, 0.0),
                                  Eigen::Vector3d(0.9, -0.45, 1.0), Eigen::Vector3d(0.123456, -0.654321, -0.2)}) {
    const Eigen::Vector2d back = top.pixel_to_world(top.world_to_pixel(p));
    EXPECT_NEAR(back.x(), p.x(), 1e-12);
    EXPECT_NEAR(back.y(), p.y(), 1e-12);
  }
  // And pixel → world → pixel.
  const cv::Point2d pixel(123.25, 456.75);
  const Eigen::Vector2d world = top.pixel_to_world(pixel);
  const cv::Point2d again = top.world_to_pixel({world.x(), world.y(), 0.0});
  EXPECT_NEAR(again.x, pixel.x, 1e-9);
  EXPECT_NEAR(again.y, pixel.y, 1e-9);
}

TEST(TopViewProjection, RejectsNonFinitePoints) {
  const TopViewProjection top(RenderOptions{});
  EXPECT_FALSE(top.project({std::numeric_limits<double>::quiet_NaN(), 0, 0}));
  EXPECT_FALSE(top.project({0, std::numeric_limits<double>::infinity(), 0}));
}

TEST(ObliqueProjection, TargetAtCentreAndDepthAlongView) {
  RenderOptions options;
  const ObliqueProjection oblique(options);
  const cv::Rect view = scene_layout(options).oblique_view;
  EXPECT_EQ(oblique.viewport(), view);
  const auto target = oblique.project(options.oblique.target);
  ASSERT_TRUE(target);
  EXPECT_NEAR(target->pixel.x, view.x + (view.width - 1) / 2.0, 1e-9);
  EXPECT_NEAR(target->pixel.y, view.y + (view.height - 1) / 2.0, 1e-9);
  EXPECT_NEAR(target->depth, (options.oblique.target - options.oblique.eye).norm(), 1e-9);

  // Camera axes are orthonormal, image up has a positive world-z component, right is horizontal.
  EXPECT_NEAR(oblique.right().norm(), 1.0, 1e-12);
  EXPECT_NEAR(oblique.up().norm(), 1.0, 1e-12);
  EXPECT_NEAR(oblique.right().dot(oblique.up()), 0.0, 1e-12);
  EXPECT_NEAR(oblique.right().dot(oblique.forward()), 0.0, 1e-12);
  EXPECT_NEAR(oblique.right().z(), 0.0, 1e-12);
  EXPECT_GT(oblique.up().z(), 0.0);

  // A point above the target is higher in the image; a point farther away is deeper.
  const auto above = oblique.project(options.oblique.target + Eigen::Vector3d(0, 0, 0.2));
  ASSERT_TRUE(above);
  EXPECT_LT(above->pixel.y, target->pixel.y);
  const auto farther = oblique.project(options.oblique.target + 0.5 * oblique.forward());
  ASSERT_TRUE(farther);
  EXPECT_GT(farther->depth, target->depth);
  EXPECT_NEAR(farther->pixel.x, target->pixel.x, 1e-9);

  // Pixels per metre is the focal length over depth.
  EXPECT_NEAR(oblique.pixels_per_metre(options.oblique.target), oblique.focal_length() / target->depth, 1e-9);
  EXPECT_NEAR(oblique.focal_length(), 0.5 * view.height / std::tan(0.5 * options.oblique.vertical_fov_deg * M_PI / 180),
              1e-9);
}

TEST(ObliqueProjection, PointsBehindTheCameraAreNotProjected) {
  RenderOptions options;
  const ObliqueProjection oblique(options);
  EXPECT_FALSE(oblique.project(options.oblique.eye - oblique.forward()));
  EXPECT_FALSE(oblique.project(options.oblique.eye));
  EXPECT_FALSE(oblique.project({std::numeric_limits<double>::quiet_NaN(), 0, 0}));
  EXPECT_TRUE(oblique.toward_camera({0.5, 0, 0}).isApprox((options.oblique.eye - Eigen::Vector3d(0.5, 0, 0)).normalized()));
}

TEST(ObliqueProjection, RejectsDegenerateCameras) {
  RenderOptions options;
  options.oblique.target = options.oblique.eye;
  EXPECT_THROW(ObliqueProjection{options}, InvalidArgumentError);
  options = RenderOptions{};
  options.oblique.eye = options.oblique.target + Eigen::Vector3d(0, 0, 2.0);  // straight down
  EXPECT_THROW(ObliqueProjection{options}, InvalidArgumentError);
  options = RenderOptions{};
  options.oblique.vertical_fov_deg = 0.5;
  EXPECT_THROW(ObliqueProjection{options}, InvalidArgumentError);
  options.oblique.vertical_fov_deg = 175.0;
  EXPECT_THROW(ObliqueProjection{options}, InvalidArgumentError);
  options = RenderOptions{};
  options.oblique.eye.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ObliqueProjection{options}, InvalidArgumentError);
}

}  // namespace
}  // namespace stap::render
