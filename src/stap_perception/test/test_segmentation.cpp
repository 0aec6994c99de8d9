// Boxes on rendered scenes: positions and yaws against the exact state, tipped boxes, absent boxes, the
// colour calibration.
#include <gtest/gtest.h>

#include "perception_test_helpers.hpp"
#include "stap_perception/color_calibration.hpp"

namespace stap::perception {
namespace {

using testing::cell_camera;
using testing::cell_config;

void expect_boxes_match(const WorldSnapshot& s, const PerceptionResult& r, double tolerance_m) {
  int boxes = 0;
  for (const SceneObject& truth : s.objects) {
    if (truth.kind != ObjectKind::kBox) continue;
    const PerceivedObject* seen = r.find(truth.name);
    ASSERT_NE(seen, nullptr) << truth.name;
    EXPECT_LT((seen->object.state.pose.position - truth.state.pose.position).norm(), tolerance_m) << truth.name;
    const double d = yaw_of(seen->object.state.pose.orientation) - yaw_of(truth.state.pose.orientation);
    EXPECT_LT(std::abs(symmetric_yaw(d, truth.state.box_size)), 0.06) << truth.name;
    EXPECT_GT(seen->confidence, 0.3) << truth.name;
    EXPECT_GT(seen->evidence.pixels, 100) << truth.name;
    ++boxes;
  }
  EXPECT_GT(boxes, 0);
}

TEST(Segmentation, BoxesOfAPackingSceneWithNoise) {
  const WorldSnapshot s = testing::task_scene("constrained_packing_1", 0);
  const SyntheticView view = SyntheticCamera(cell_camera(), cell_config()).render(s, NoiseModel{}, 1);
  const PerceptionResult r = Perception(view.believed_camera, cell_config()).perceive(view.image);
  ASSERT_EQ(r.status, PerceptionStatus::kOk) << r.message;
  expect_boxes_match(s, r, 0.006);
  for (const PerceivedObject& o : r.objects) {
    if (o.object.kind == ObjectKind::kBox) {
      EXPECT_TRUE(s.find_object(o.object.name)) << "invented " << o.object.name;
    }
  }
}

TEST(Segmentation, ABoxOnTheRack) {
  WorldSnapshot s = testing::task_scene("hook_reach_1", 0);
  const SceneObject* rack = s.find_object("rack");
  for (SceneObject& o : s.objects) {
    if (o.name != "blue_box") continue;
    o.state.pose.position = rack->state.pose.position + Eigen::Vector3d(0.02, 0.0, 0.5 * o.state.box_size.z());
    o.state.pose.orientation = yaw_quaternion(0.3);
  }
  const SyntheticView view = SyntheticCamera(cell_camera(), cell_config()).render(s, NoiseModel::none(), 0);
  const PerceptionResult r = Perception(cell_camera(), cell_config()).perceive(view.image);
  const PerceivedObject* box = r.find("blue_box");
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->support, "rack");
  expect_boxes_match(s, r, 0.004);
}

// The cyan box stands at the rack's far edge, farther from the camera than the rack's frame: painted by the
// frames' distance alone, the rack's top hid three quarters of it and perception rejected it as mostly hidden.
TEST(Segmentation, ABoxAtTheRacksFarEdgeIsSeenOnTopOfTheRack) {
  const WorldSnapshot s = testing::task_scene("constrained_packing_1", 21);
  const SyntheticView view = SyntheticCamera(cell_camera(), cell_config()).render(s, NoiseModel::none(), 0);
  const SceneObject* cyan = s.find_object("cyan_box");
  ASSERT_NE(cyan, nullptr);
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    if (s.objects[i].name == "cyan_box") {
      EXPECT_GT(view.objects[i].visible_fraction(), 0.95) << "nothing covers it";
    }
  }
  const PerceptionResult r = Perception(cell_camera(), cell_config()).perceive(view.image);
  const PerceivedObject* box = r.find("cyan_box");
  ASSERT_NE(box, nullptr) << "the cyan box on the rack";
  EXPECT_EQ(box->support, "rack");
  EXPECT_LT((box->object.state.pose.position - cyan->state.pose.position).norm(), 0.004);
}

TEST(Segmentation, TippedBoxIsRejectedWithTheReason) {
  WorldSnapshot s = testing::task_scene("hook_reach_1", 0);
  for (SceneObject& o : s.objects) {
    if (o.name != "blue_box") continue;
    o.state.pose.position = Eigen::Vector3d(0.70, 0.15, 0.5 * o.state.box_size.x());
    o.state.pose.orientation = yaw_quaternion(0.4) * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  }
  const SyntheticView view = SyntheticCamera(cell_camera(), cell_config()).render(s, NoiseModel{}, 2);
  const PerceptionResult r = Perception(view.believed_camera, cell_config()).perceive(view.image);
  EXPECT_EQ(r.find("blue_box"), nullptr);
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_EQ(r.rejected[0].name, "blue_box");
  EXPECT_NE(r.rejected[0].reason.find("tipped"), std::string::npos) << r.rejected[0].reason;
}

TEST(Segmentation, AnAbsentBoxIsNotGuessed) {
  WorldSnapshot s = testing::task_scene("hook_reach_1", 0);
  s.objects.erase(std::remove_if(s.objects.begin(), s.objects.end(), [](const SceneObject& o) { return o.name == "blue_box"; }),
                  s.objects.end());
  const SyntheticView view = SyntheticCamera(cell_camera(), cell_config()).render(s, NoiseModel{}, 3);
  const PerceptionResult r = Perception(view.believed_camera, cell_config()).perceive(view.image);
  for (const PerceivedObject& o : r.objects) EXPECT_NE(o.object.kind, ObjectKind::kBox) << o.object.name;
  EXPECT_TRUE(r.rejected.empty());
}

TEST(Segmentation, CalibrationFromALabelledImage) {
  const WorldSnapshot s = testing::task_scene("constrained_packing_1", 0);
  const SyntheticView view = SyntheticCamera(cell_camera(), cell_config()).render(s, NoiseModel{}, 4);
  for (const ObjectTruth& t : view.objects) {
    const SceneObject* o = s.find_object(t.name);
    if (o->kind != ObjectKind::kBox || t.visible_pixels < 200) continue;
    const BoxColorConfig c = calibrate_color(view.image, view.labels, t.label, t.name);
    const ThresholdQuality q = threshold_quality(view.image, view.labels, t.label, c);
    EXPECT_GT(q.own, 0.9) << t.name;
    EXPECT_LT(q.others, 0.002) << t.name;
  }
  EXPECT_THROW(calibrate_color(view.image, view.labels, 199, "nothing"), InvalidArgumentError);
}

TEST(Segmentation, EquivalentYawsFollowTheFootprintsSymmetry) {
  const Eigen::Vector3d square(0.05, 0.05, 0.118), oblong(0.05, 0.08, 0.1);
  EXPECT_NEAR(equivalent_yaw_nearest(0.1, 1.6, square), 0.1 + M_PI / 2, 1e-12) << "a quarter turn";
  EXPECT_NEAR(equivalent_yaw_nearest(0.1, 1.6, oblong), 0.1, 1e-12) << "an oblong box has no quarter-turn twin";
  EXPECT_NEAR(equivalent_yaw_nearest(0.1, 2.9, oblong), 0.1 - M_PI, 1e-12) << "a half turn, wrapped into (-pi, pi]";
  EXPECT_NEAR(equivalent_yaw_nearest(-0.1, 2.9, oblong), M_PI - 0.1, 1e-12) << "a half turn";
  EXPECT_NEAR(equivalent_yaw_nearest(0.7, -2.5, square), 0.7 - M_PI, 1e-12);
  EXPECT_NEAR(equivalent_yaw_nearest(-0.3, -0.25, square), -0.3, 1e-12) << "already the nearest";
}

}  // namespace
}  // namespace stap::perception
