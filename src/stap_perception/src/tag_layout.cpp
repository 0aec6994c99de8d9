#include "stap_perception/tag_layout.hpp"

#include <cmath>

namespace stap::perception {

std::array<Eigen::Vector3d, 4> face_up_tag_corners(const Eigen::Vector3d& center, double yaw, double size) {
  const Eigen::Vector3d right(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d up(-std::sin(yaw), std::cos(yaw), 0.0);
  const double h = 0.5 * size;
  return {center - h * right - h * up, center + h * right - h * up, center + h * right + h * up,
          center - h * right + h * up};
}

std::vector<KnownTag> known_tags(const PerceptionConfig& config) {
  validate(config);
  std::vector<KnownTag> out;
  const TagListConfig& list = config.apriltag.tag;
  for (const TagMount& m : config.mounts) {
    for (std::size_t i = 0; i < list.ids.size(); ++i) {
      if (list.frames[i] != m.frame) continue;
      KnownTag t;
      t.id = list.ids[i];
      t.frame = m.frame;
      t.size = tag_size(config.apriltag, i);
      t.object = m.object;
      t.center = Eigen::Vector3d(m.position[0], m.position[1], m.position[2]);
      t.yaw = m.yaw;
      t.corners = face_up_tag_corners(t.center, t.yaw, t.size);
      out.push_back(t);
    }
  }
  return out;
}

const KnownTag* find_tag(const std::vector<KnownTag>& tags, int id) {
  for (const KnownTag& t : tags) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

}  // namespace stap::perception
