// The camera pose and the poses of the objects resting on the table in one least-squares fit of every tag corner.
// With one or two table tags in view (the others under a box, the rack or the arm) the camera's tilt is poorly
// fixed, and the rack's top, 16 cm above the table, lands millimetres off; the resting objects' tags, whose heights
// are known, fix it: each adds eight corner coordinates for three unknowns (x, y, yaw).
#include <cmath>

#include "stap_perception/tag_pose.hpp"

#include "levenberg_marquardt.hpp"

namespace stap::perception {

namespace {

struct CornerObservation {
  int object = -1;          // -1: a table tag (model in the world frame), else an index into the resting objects
  Eigen::Vector3d model;    // corner in the world (table) or the object frame
  Eigen::Vector2d pixel;
};

struct Resting {
  std::size_t index;        // into the object poses
  double z;                 // frame height while resting
};

Eigen::Isometry3d planar_pose(double x, double y, double yaw, double z) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.translation() = Eigen::Vector3d(x, y, z);
  return out;
}

// Parameters: rotation and translation increments of camera_from_world (6), then x, y, yaw per resting object.
struct Problem {
  const PinholeCamera& camera;
  Eigen::Isometry3d camera_from_world0;
  std::vector<CornerObservation> corners;
  std::vector<Resting> resting;

  Eigen::Isometry3d camera_from_world(const Eigen::VectorXd& p) const {
    Eigen::Isometry3d out = camera_from_world0;
    const Eigen::Vector3d w = p.head<3>();
    const double angle = w.norm();
    if (angle > 0) out.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * out.linear();
    out.translation() += p.segment<3>(3);
    return out;
  }
  void residuals(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
    const Eigen::Isometry3d c = camera_from_world(p);
    r.resize(2 * corners.size());
    for (std::size_t i = 0; i < corners.size(); ++i) {
      Eigen::Vector3d world = corners[i].model;
      if (corners[i].object >= 0) {
        const int k = 6 + 3 * corners[i].object;
        world = planar_pose(p[k], p[k + 1], p[k + 2], resting[corners[i].object].z) * world;
      }
      const auto q = camera.project(c * world);
      r.segment<2>(2 * i) = q ? Eigen::Vector2d(*q - corners[i].pixel) : Eigen::Vector2d(1e3, 1e3);
    }
  }
};

}  // namespace

Eigen::Isometry3d refine_camera_with_resting_objects(const PinholeCamera& camera,
                                                     const Eigen::Isometry3d& world_from_camera,
                                                     const std::vector<TagDetection>& detections,
                                                     const std::vector<KnownTag>& known,
                                                     std::vector<TaggedObjectPose>& objects,
                                                     const PerceptionConfig& config) {
  Problem problem{camera, world_from_camera.inverse(), {}, {}};
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].resting && objects[i].rms_px <= config.planar_max_residual) {
      problem.resting.push_back({i, objects[i].world_from_object.translation().z()});
    }
  }
  if (problem.resting.empty()) return world_from_camera;
  for (const TagDetection& d : detections) {
    const KnownTag* k = find_tag(known, d.id);
    if (!k) continue;
    int object = -2;
    if (k->object == "table") object = -1;
    for (std::size_t j = 0; j < problem.resting.size(); ++j) {
      if (objects[problem.resting[j].index].object == k->object) object = static_cast<int>(j);
    }
    if (object == -2) continue;  // an object that is not resting (lifted, tilted): it says nothing of the camera
    for (int c = 0; c < 4; ++c) problem.corners.push_back({object, k->corners[c], d.corners[c]});
  }
  const int n = 6 + 3 * static_cast<int>(problem.resting.size());
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
  for (std::size_t j = 0; j < problem.resting.size(); ++j) {
    const Eigen::Isometry3d& t = objects[problem.resting[j].index].world_from_object;
    p.segment<3>(6 + 3 * j) << t.translation().x(), t.translation().y(), std::atan2(t.linear()(1, 0), t.linear()(0, 0));
  }
  // Plain least squares; the start (the table tags' pose and the planar fits) is close, so a few iterations do.
  const auto residuals = [&](const Eigen::VectorXd& q, Eigen::VectorXd& out) { problem.residuals(q, out); };
  const auto cost = [](const Eigen::VectorXd& out) { return out.squaredNorm(); };
  const auto weight = [](double) { return 1.0; };
  const auto converged = [](double before, double after, const Eigen::VectorXd&) {
    return before - after < 1e-10 * (1.0 + before);
  };
  detail::LevenbergMarquardtOptions options;
  options.iterations = 20;
  options.attempts = 8;
  options.lambda = 1e-4;
  options.min_lambda = 1e-9;
  options.diagonal_floor = 1e-12;
  Eigen::VectorXd r;
  double final_cost = 0.0;
  p = detail::levenberg_marquardt(residuals, cost, weight, converged, p, Eigen::VectorXd::Constant(n, 1e-7), options,
                                  final_cost, r);
  for (std::size_t k = 0; k < problem.resting.size(); ++k) {
    TaggedObjectPose& o = objects[problem.resting[k].index];
    o.world_from_object = planar_pose(p[6 + 3 * k], p[7 + 3 * k], p[8 + 3 * k], problem.resting[k].z);
    double sum = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < problem.corners.size(); ++i) {
      if (problem.corners[i].object != static_cast<int>(k)) continue;
      sum += r.segment<2>(2 * i).squaredNorm();
      ++count;
    }
    o.rms_px = count ? std::sqrt(sum / count) : o.rms_px;
  }
  return problem.camera_from_world(p).inverse();
}

}  // namespace stap::perception
