// Tags drawn by the synthetic camera at known poses: detection, the camera pose from the table tags, and the
// hook and rack poses from theirs.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "perception_test_helpers.hpp"
#include "stap_core/errors.hpp"
#include "stap_perception/tag_pose.hpp"

namespace stap::perception {
namespace {

using testing::cell_camera;
using testing::cell_config;

class TagPose : public ::testing::Test {
 protected:
  void SetUp() override {
    snapshot_ = testing::task_scene("hook_reach_1", 0);
    view_ = SyntheticCamera(cell_camera(), cell_config()).render(snapshot_, NoiseModel::none(), 0);
  }
  WorldSnapshot snapshot_;
  SyntheticView view_;
};

TEST_F(TagPose, FamilyNamesAsApriltagRosAndTheLibrary) {
  EXPECT_EQ(TagFamily("36h11").name(), "tag36h11");
  EXPECT_EQ(TagFamily("tag36h11").name(), "tag36h11");
  EXPECT_EQ(TagFamily("25h9").name(), "tag25h9");
  EXPECT_EQ(TagFamily("36h11").bitmap(0).cols, 10);
  EXPECT_EQ(TagFamily("36h11").width_at_border(), 8);
  EXPECT_THROW(TagFamily("36h12"), InvalidArgumentError);
  EXPECT_THROW(TagFamily("36h11").bitmap(100000), InvalidArgumentError);
}

TEST_F(TagPose, EveryVisibleTagIsDetectedWithItsCorners) {
  const PerceptionConfig config = cell_config();
  TagDetector detector(config.apriltag);
  cv::Mat gray;
  cv::cvtColor(view_.image, gray, cv::COLOR_BGR2GRAY);
  const std::vector<TagDetection> found = detector.detect(gray);
  const PinholeCamera camera(cell_camera());
  const std::vector<KnownTag> known = known_tags(config);
  int checked = 0;
  for (const TagTruth& t : view_.tags) {
    if (t.visible_fraction < 0.99 || !t.inside_image) continue;
    const auto it = std::find_if(found.begin(), found.end(), [&](const TagDetection& d) { return d.id == t.id; });
    ASSERT_NE(it, found.end()) << "tag " << t.id << " (" << t.min_edge_px << " px) not detected";
    const KnownTag* k = find_tag(known, t.id);
    const SceneObject* host = snapshot_.find_object(k->object);
    const Eigen::Isometry3d world_from_object =
        k->object == "table" || !host ? Eigen::Isometry3d::Identity() : host->state.pose.isometry();
    for (int c = 0; c < 4; ++c) {
      const auto expected = camera.project(cell_camera().parent_from_camera.inverse() * (world_from_object * k->corners[c]));
      EXPECT_LT((*expected - it->corners[c]).norm(), 0.6) << "tag " << t.id << " corner " << c;
    }
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST_F(TagPose, TableTagsLocateTheCamera) {
  const PerceptionConfig config = cell_config();
  TagDetector detector(config.apriltag);
  cv::Mat gray;
  cv::cvtColor(view_.image, gray, cv::COLOR_BGR2GRAY);
  const PinholeCamera camera(cell_camera());
  const auto estimate = estimate_camera_pose(camera, detector.detect(gray), known_tags(config));
  ASSERT_TRUE(estimate);
  EXPECT_GE(estimate->tag_ids.size(), 3u);
  const Eigen::Isometry3d truth = cell_camera().parent_from_camera;
  EXPECT_LT((estimate->world_from_camera.translation() - truth.translation()).norm(), 0.003);
  EXPECT_LT(Eigen::AngleAxisd(estimate->world_from_camera.linear().transpose() * truth.linear()).angle(), 0.003);
  EXPECT_LT(estimate->rms_px, 0.5);
}

TEST_F(TagPose, HookAndRackFromTheirTags) {
  const Perception perception(cell_camera(), cell_config());
  const PerceptionResult r = perception.perceive(view_.image);
  ASSERT_EQ(r.status, PerceptionStatus::kOk) << r.message;
  for (const char* name : {"hook", "rack"}) {
    const PerceivedObject* seen = r.find(name);
    ASSERT_NE(seen, nullptr) << name;
    const SceneObject* truth = snapshot_.find_object(name);
    EXPECT_LT((seen->object.state.pose.position - truth->state.pose.position).norm(), 0.002) << name;
    EXPECT_LT(rotation_angle_between(seen->object.state.pose.orientation, truth->state.pose.orientation), 0.02) << name;
    EXPECT_EQ(seen->support, "table");
    EXPECT_GT(seen->confidence, 0.5);
    EXPECT_FALSE(seen->evidence.tag_ids.empty());
  }
  const PerceivedObject* hook = r.find("hook");
  EXPECT_DOUBLE_EQ(hook->object.state.handle_length, 0.38);
}

// Hook Reach 1 seed 10: the arm, the rack and the blue box hide three of the four table tags. The camera's pose
// from the one left is tilted enough to put the hook 5.6 mm and the rack 3.0 mm off; refined together with the
// resting hook's and rack's tags, whose heights are known, both come within 3 and 1.5 mm.
TEST(TagPoseRefinement, RestingObjectsFixTheCameraWhenOneTableTagIsInView) {
  const WorldSnapshot s = testing::task_scene("hook_reach_1", 10);
  const SyntheticView view = SyntheticCamera(cell_camera(), cell_config()).render(s, NoiseModel::none(), 0);
  const PerceptionResult r = Perception(cell_camera(), cell_config()).perceive(view.image);
  ASSERT_EQ(r.status, PerceptionStatus::kOk) << r.message;
  ASSERT_EQ(r.table_tags.size(), 1u) << "the case under test: one table tag in view";
  for (const auto& [name, tolerance] : {std::pair{"hook", 0.0035}, std::pair{"rack", 0.002}}) {
    const PerceivedObject* seen = r.find(name);
    ASSERT_NE(seen, nullptr) << name;
    const SceneObject* truth = s.find_object(name);
    EXPECT_LT((seen->object.state.pose.position - truth->state.pose.position).norm(), tolerance) << name;
    // The simulator's objects rest 1 mm into the table (its contacts' surface layer): support_depth.
    EXPECT_LT(std::abs(seen->object.state.pose.position.z() - truth->state.pose.position.z()), 0.0003) << name;
    EXPECT_EQ(seen->support, "table") << name;
  }
}

TEST_F(TagPose, LiftedTagGivesAFreePose) {
  // The hook raised 10 cm and tilted: its corners no longer fit a resting hook, so the 6-DoF pose stands.
  WorldSnapshot lifted = snapshot_;
  for (SceneObject& o : lifted.objects) {
    if (o.name != "hook") continue;
    o.state.pose.position.z() += 0.10;
    o.state.pose.orientation = o.state.pose.orientation * Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  }
  const SyntheticView view = SyntheticCamera(cell_camera(), cell_config()).render(lifted, NoiseModel::none(), 0);
  const PerceptionResult r = Perception(cell_camera(), cell_config()).perceive(view.image);
  const PerceivedObject* hook = r.find("hook");
  ASSERT_NE(hook, nullptr);
  EXPECT_EQ(hook->support, "");
  const SceneObject* truth = lifted.find_object("hook");
  EXPECT_LT((hook->object.state.pose.position - truth->state.pose.position).norm(), 0.02);
}

}  // namespace
}  // namespace stap::perception
