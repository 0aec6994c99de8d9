// Tagged objects (hook, rack) from their tags: a planar fit on the resting plane when the tags agree with it,
// otherwise the 6-DoF pose of the largest tag.
#include <algorithm>
#include <cmath>
#include <map>

#include "stap_perception/tag_pose.hpp"

namespace stap::perception {

namespace {

struct Correspondence {
  Eigen::Vector3d model;   // corner in the object frame
  Eigen::Vector2d pixel;
};

// Least-squares rigid transform in the plane (2-D Procrustes): world_xy ≈ R(yaw) model_xy + t.
Eigen::Isometry3d planar_fit(const std::vector<Eigen::Vector2d>& world_xy, const std::vector<Eigen::Vector2d>& model_xy,
                             double z) {
  Eigen::Vector2d mw = Eigen::Vector2d::Zero(), mm = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < world_xy.size(); ++i) {
    mw += world_xy[i];
    mm += model_xy[i];
  }
  mw /= world_xy.size();
  mm /= model_xy.size();
  double s = 0.0, c = 0.0;
  for (std::size_t i = 0; i < world_xy.size(); ++i) {
    const Eigen::Vector2d a = model_xy[i] - mm, b = world_xy[i] - mw;
    c += a.dot(b);
    s += a.x() * b.y() - a.y() * b.x();
  }
  const double yaw = std::atan2(s, c);
  const Eigen::Rotation2Dd r(yaw);
  const Eigen::Vector2d t = mw - r * mm;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.translation() = Eigen::Vector3d(t.x(), t.y(), z);
  return out;
}

double rms(const PinholeCamera& camera, const Eigen::Isometry3d& camera_from_object,
           const std::vector<Correspondence>& points) {
  double sum = 0.0;
  for (const Correspondence& c : points) {
    const auto p = camera.project(camera_from_object * c.model);
    sum += p ? (*p - c.pixel).squaredNorm() : 1e6;
  }
  return std::sqrt(sum / std::max<std::size_t>(1, points.size()));
}

}  // namespace

std::vector<TaggedObjectPose> estimate_object_poses(const PinholeCamera& camera,
                                                    const Eigen::Isometry3d& world_from_camera,
                                                    const std::vector<TagDetection>& detections,
                                                    const std::vector<KnownTag>& known, const PerceptionConfig& config) {
  std::vector<TaggedObjectPose> out;
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
  for (const TaggedObjectConfig& object : config.objects) {
    std::vector<Correspondence> points;
    TaggedObjectPose pose;
    pose.object = object.name;
    pose.min_edge_px = 1e300;
    const TagDetection* largest = nullptr;
    const KnownTag* largest_known = nullptr;
    for (const TagDetection& d : detections) {
      const KnownTag* k = find_tag(known, d.id);
      if (!k || k->object != object.name) continue;
      pose.tag_ids.push_back(d.id);
      pose.min_edge_px = std::min(pose.min_edge_px, d.min_edge());
      pose.decision_margin = std::max(pose.decision_margin, d.decision_margin);
      for (int i = 0; i < 4; ++i) points.push_back({k->corners[i], d.corners[i]});
      if (!largest || d.min_edge() > largest->min_edge()) {
        largest = &d;
        largest_known = k;
      }
    }
    if (!largest) continue;

    // Resting on the table is the rule: intersect every corner's ray with its tag's plane and fit x, y, yaw,
    // which is far more precise than one small tag's full pose (whose tilt is poorly observed and can flip).
    // Only when the corners do not fit a resting object does the largest tag's 6-DoF pose stand instead.
    const double resting_z = object.resting_z - config.support_depth;  // sunk into the table as it rests
    std::vector<Eigen::Vector2d> world_xy, model_xy;
    for (const Correspondence& c : points) {
      const auto hit = intersect_horizontal_plane(camera, world_from_camera, c.pixel, resting_z + c.model.z());
      if (!hit) continue;
      world_xy.push_back(hit->head<2>());
      model_xy.push_back(c.model.head<2>());
    }
    bool resting = false;
    double planar_rms = 1e300;
    if (world_xy.size() == points.size()) {
      pose.world_from_object = planar_fit(world_xy, model_xy, resting_z);
      planar_rms = rms(camera, camera_from_world * pose.world_from_object, points);
      resting = planar_rms <= config.planar_max_residual;
    }
    if (!resting) {
      const Eigen::Isometry3d free_pose = world_from_camera * camera_from_tag(camera, *largest, largest_known->size) *
                                          object_from_tag(*largest_known).inverse();
      if (rms(camera, camera_from_world * free_pose, points) < planar_rms) {
        pose.world_from_object = free_pose;
      } else {
        resting = planar_rms < 1e300;
      }
    }
    pose.resting = resting;
    pose.rms_px = rms(camera, camera_from_world * pose.world_from_object, points);
    out.push_back(pose);
  }
  return out;
}

}  // namespace stap::perception
