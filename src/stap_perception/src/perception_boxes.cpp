// The box stage of Perception::perceive: segment, fit on every plausible support, reject what cannot be trusted.
#include <cmath>

#include "stap_perception/color_segmentation.hpp"
#include "stap_perception/perception.hpp"

namespace stap::perception {

namespace {

struct Support {
  std::string name;
  double z = 0.0;
  // The supporting object's frame and top half-extents (none for the table).
  const PerceivedObject* object = nullptr;
};

bool over(const Support& s, const Eigen::Vector3d& p, double margin) {
  const Eigen::Vector3d local = s.object->object.state.pose.isometry().inverse() * p;
  const Eigen::Vector3d& size = s.object->object.state.box_size;
  return std::abs(local.x()) <= 0.5 * size.x() - margin && std::abs(local.y()) <= 0.5 * size.y() - margin;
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
  std::vector<Support> supports{{"table", 0.0, nullptr}};
  for (const PerceivedObject& o : result.objects) {
    if (o.object.kind == ObjectKind::kRack && o.support == "table") {
      supports.push_back({o.object.name, o.object.state.pose.position.z(), &o});
    }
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
      bool plausible = true;
      if (s.object) {
        plausible = over(s, centre, fc.support_margin);
      } else {
        for (const Support& r : supports) plausible = plausible && (!r.object || !over(r, centre, 0.0));
      }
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
    PerceivedObject o;
    o.object.name = blob.name;
    o.object.kind = ObjectKind::kBox;
    Pose pose;
    pose.position = best.world_from_box.translation();
    pose.orientation = yaw_quaternion(symmetric_yaw(best.yaw, size));
    o.object.state = ObjectState::box_shaped(pose, size);
    o.support = best_support->name;
    o.evidence = evidence;
    o.confidence = best.inlier_fraction * std::min(1.0, best.coverage) * std::exp(-best.rms_px / 2.0);
    result.objects.push_back(o);
  }
}

}  // namespace stap::perception
