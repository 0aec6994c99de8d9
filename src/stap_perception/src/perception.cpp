#include "stap_perception/perception.hpp"

#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "stap_core/errors.hpp"
#include "stap_perception/color_segmentation.hpp"
#include "stap_perception/tag_pose.hpp"

namespace stap::perception {

const char* to_string(PerceptionStatus status) {
  switch (status) {
    case PerceptionStatus::kOk: return "ok";
    case PerceptionStatus::kNoTableTag: return "no_table_tag";
    case PerceptionStatus::kBadTableFit: return "bad_table_fit";
  }
  return "unknown";
}

const PerceivedObject* PerceptionResult::find(const std::string& name) const {
  for (const PerceivedObject& o : objects) {
    if (o.object.name == name) return &o;
  }
  return nullptr;
}

std::vector<SceneObject> PerceptionResult::scene_objects() const {
  std::vector<SceneObject> out;
  for (const PerceivedObject& o : objects) out.push_back(o.object);
  return out;
}

Perception::Perception(CameraInfo camera, PerceptionConfig config)
    : camera_(std::move(camera)), config_(std::move(config)), known_(known_tags(config_)), detector_(config_.apriltag) {}

namespace {

Pose pose_of(const Eigen::Isometry3d& t) {
  Pose p;
  p.position = t.translation();
  p.orientation = Eigen::Quaterniond(t.linear()).normalized();
  return p;
}

PerceivedObject tagged_object(const TaggedObjectConfig& c, const TaggedObjectPose& pose,
                              const std::vector<TagDetection>& tags) {
  PerceivedObject o;
  o.object.name = c.name;
  o.object.kind = object_kind_from_string(c.kind);
  const Pose p = pose_of(pose.world_from_object);
  if (o.object.kind == ObjectKind::kHook) {
    o.object.state = ObjectState::hook_shaped(p, c.head_length, c.handle_length, c.handle_y);
  } else {
    o.object.state = ObjectState::box_shaped(p, Eigen::Vector3d(c.box_size[0], c.box_size[1], c.box_size[2]));
  }
  o.support = pose.resting ? "table" : "";
  o.evidence.tag_ids = pose.tag_ids;
  o.evidence.residual_px = pose.rms_px;
  std::vector<cv::Point> points;
  for (const TagDetection& t : tags) {
    for (int id : pose.tag_ids) {
      if (t.id != id) continue;
      for (const auto& corner : t.corners) {
        o.evidence.outline.push_back(corner);
        points.emplace_back(static_cast<int>(std::lround(corner.x())), static_cast<int>(std::lround(corner.y())));
      }
    }
  }
  if (!points.empty()) {
    o.evidence.bbox = cv::boundingRect(points);
    o.evidence.pixels = static_cast<int>(cv::contourArea(points));
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const auto& q : o.evidence.outline) sum += q;
    o.evidence.centroid = sum / static_cast<double>(o.evidence.outline.size());
  }
  // A clear decode and corners that agree with the fitted pose; the margin saturates near 50 for good tags.
  o.confidence = std::min(1.0, pose.decision_margin / 50.0) * std::exp(-pose.rms_px / 2.0);
  return o;
}

}  // namespace

PerceptionResult Perception::perceive(const cv::Mat& bgr) const {
  const auto started = std::chrono::steady_clock::now();
  if (bgr.empty()) throw InvalidArgumentError("perception: empty image");
  if (bgr.type() != CV_8UC3) throw InvalidArgumentError("perception: expected an 8-bit BGR image");
  if (bgr.cols != camera_.width() || bgr.rows != camera_.height()) {
    throw InvalidArgumentError("perception: image is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                               " but the camera '" + camera_.info().camera_name + "' is " +
                               std::to_string(camera_.width()) + "x" + std::to_string(camera_.height()));
  }
  PerceptionResult result;
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  result.tags = detector_.detect(gray);

  const auto camera_pose = estimate_camera_pose(camera_, result.tags, known_);
  auto finish = [&]() {
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return result;
  };
  if (!camera_pose) {
    result.status = PerceptionStatus::kNoTableTag;
    result.message = "no table tag in view (" + std::to_string(result.tags.size()) +
                     " other tags): the camera cannot be located, nothing is reported";
    return finish();
  }
  result.world_from_camera = camera_pose->world_from_camera;
  result.table_rms_px = camera_pose->rms_px;
  result.table_tags = camera_pose->tag_ids;
  if (camera_pose->rms_px > config_.max_table_reprojection) {
    result.status = PerceptionStatus::kBadTableFit;
    result.message = "the table tags' corners disagree: RMS reprojection " + std::to_string(camera_pose->rms_px) +
                     " px > " + std::to_string(config_.max_table_reprojection) + " px (wrong tag layout or camera file?)";
    return finish();
  }

  PerceivedObject table;
  table.object.name = "table";
  table.object.kind = ObjectKind::kTable;
  table.object.state.pose.position = Eigen::Vector3d(config_.table_center[0], config_.table_center[1], config_.table_center[2]);
  table.confidence = 1.0;
  table.evidence.tag_ids = camera_pose->tag_ids;
  table.evidence.residual_px = camera_pose->rms_px;
  result.objects.push_back(table);

  std::vector<TaggedObjectPose> tagged =
      estimate_object_poses(camera_, result.world_from_camera, result.tags, known_, config_);
  std::vector<bool> joint;
  for (const TaggedObjectPose& t : tagged) joint.push_back(t.resting && t.rms_px <= config_.planar_max_residual);
  result.world_from_camera =
      refine_camera_with_resting_objects(camera_, result.world_from_camera, result.tags, known_, tagged, config_);
  // The objects outside the joint fit (lifted, tilted) once more from the refined camera.
  const std::vector<TaggedObjectPose> again =
      estimate_object_poses(camera_, result.world_from_camera, result.tags, known_, config_);
  for (std::size_t i = 0; i < tagged.size(); ++i) {
    for (const TaggedObjectPose& a : again) {
      if (!joint[i] && a.object == tagged[i].object) tagged[i] = a;
    }
  }
  for (const TaggedObjectConfig& c : config_.objects) {
    for (const TaggedObjectPose& p : tagged) {
      if (p.object == c.name) result.objects.push_back(tagged_object(c, p, result.tags));
    }
  }
  add_boxes(bgr, result);
  return finish();
}

}  // namespace stap::perception
