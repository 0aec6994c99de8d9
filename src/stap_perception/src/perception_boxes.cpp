// The box stage of Perception::perceive: segment, fit on every plausible support, reject what cannot be trusted.
#include <cmath>

#include "stap_perception/color_segmentation.hpp"
#include "stap_perception/perception.hpp"

namespace stap::perception {

namespace {

// A copy, not a pointer into result.objects: the boxes are appended to that vector while supports are in use.
struct Support {
  std::string name;
  double z = 0.0;
  bool rack = false;
  Eigen::Isometry3d world_from_top = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

bool over(const Support& s, const Eigen::Vector3d& p, double margin) {
  const Eigen::Vector3d local = s.world_from_top.inverse() * p;
  return std::abs(local.x()) <= 0.5 * s.size.x() - margin && std::abs(local.y()) <= 0.5 * s.size.y() - margin;
}

PixelEvidence evidence_of(const ColorBlob& blob, const BoxFit& fit) {
  PixelEvidence e;
  e.bbox = blob.bbox;
  e.pixels = blob.pixels;
  e.centroid = blob.centroid;
  e.outline = fit.silhouette;
  e.residual_px = fit.rms_px;
  return e;
}

}  // namespace

void Perception::add_boxes(const cv::Mat& bgr, PerceptionResult& result) const {
  // A box sits support_depth into its support (the table's top is z = 0, a rack's top its frame), and a rack as
  // much into the table.
  const double depth = config_.support_depth;
  std::vector<Support> supports{{"table", -depth, false, {}, {}}};
  for (const PerceivedObject& o : result.objects) {
    if (o.object.kind == ObjectKind::kRack && o.support == "table") {
      supports.push_back({o.object.name, o.object.state.pose.position.z() - depth, true,
                          o.object.state.pose.isometry(), o.object.state.box_size});
    }
  }
  // A rack whose tags the boxes on it hide still holds them up: its top height stays a hypothesis, without the
  // footprint check (the silhouette's size tells the heights apart, 13 % at this camera's distance).
  for (const TaggedObjectConfig& c : config_.objects) {
    if (c.kind == "rack" && !result.find(c.name)) supports.push_back({c.name, c.resting_z - 2 * depth, false, {}, {}});
  }
  const BoxFitConfig& fc = config_.fit;
  for (const ColorBlob& blob : segment_boxes(bgr, config_)) {
    const BoxColorConfig* color = nullptr;
    for (const BoxColorConfig& c : config_.boxes) {
      if (c.name == blob.name) color = &c;
    }
    const Eigen::Vector3d size(color->size[0], color->size[1], color->size[2]);

    // Upright on every support that could hold it: on a rack only with its centre over the rack's top, on the
    // table only where no rack stands.
    BoxFit best;
    best.cost = 1e300;
    const Support* best_support = nullptr;
    for (const Support& s : supports) {
      const BoxFit fit = fit_box(camera_, result.world_from_camera, blob, size, BoxResting::kUpright, s.z, fc);
      const Eigen::Vector3d centre = fit.world_from_box.translation();
      // The table is always possible (a box can stand under a rack); a rack only with the centre over its top.
      const bool plausible = !s.rack || over(s, centre, fc.support_margin);
      if (plausible && fit.cost < best.cost) {
        best = fit;
        best_support = &s;
      }
    }
    if (!best_support) {
      result.rejected.push_back({blob.name, "no support fits: the blob is neither on the table nor on a rack", {}});
      continue;
    }
    // Lying on a side, on the same support.
    BoxFit lying;
    lying.cost = 1e300;
    for (BoxResting r : {BoxResting::kOnSideX, BoxResting::kOnSideY}) {
      if (r == BoxResting::kOnSideY && std::abs(size.x() - size.y()) < 1e-3) continue;  // same as on side x
      const BoxFit fit = fit_box(camera_, result.world_from_camera, blob, size, r, best_support->z, fc);
      if (fit.cost < lying.cost) lying = fit;
    }
    const PixelEvidence evidence = evidence_of(blob, best);
    if (lying.cost < fc.tipped_margin * best.cost) {
      result.rejected.push_back({blob.name,
                                 "tipped: the blob fits a box lying on its side (cost " + std::to_string(lying.cost) +
                                     ") far better than an upright one (" + std::to_string(best.cost) + ")",
                                 evidence_of(blob, lying)});
      continue;
    }
    if (best.inlier_fraction < 0.5 || best.rms_px > fc.max_residual) {
      result.rejected.push_back({blob.name,
                                 "the blob does not match the box's silhouette (RMS " + std::to_string(best.rms_px) +
                                     " px, " + std::to_string(static_cast<int>(100 * best.inlier_fraction)) +
                                     " % of its outline on it): occluded or mis-sized",
                                 evidence});
      continue;
    }
    const double confidence = best.inlier_fraction * std::min(1.0, best.coverage) * std::exp(-best.rms_px / 2.0);
    if (confidence < fc.min_confidence) {
      result.rejected.push_back({blob.name,
                                 "low confidence " + std::to_string(confidence) + " < " + std::to_string(fc.min_confidence) +
                                     ": the box is mostly hidden (" + std::to_string(blob.pixels) +
                                     " pixels for a silhouette " + std::to_string(1.0 / std::max(1e-9, best.coverage)) +
                                     " times larger) or does not fit",
                                 evidence});
      continue;
    }
    PerceivedObject o;
    o.object.name = blob.name;
    o.object.kind = ObjectKind::kBox;
    Pose pose;
    pose.position = best.world_from_box.translation();
    pose.orientation = yaw_quaternion(symmetric_yaw(best.yaw, size));
    o.object.state = ObjectState::box_shaped(pose, size);
    o.support = best_support->name;
    o.evidence = evidence;
    o.confidence = confidence;
    result.objects.push_back(o);
  }
}

}  // namespace stap::perception
