#include "stap_perception/perception_config.hpp"

#include <set>

namespace stap::perception {

double tag_size(const AprilTagConfig& config, std::size_t index) {
  return config.tag.sizes.empty() ? config.size : config.tag.sizes.at(index);
}

void validate(const PerceptionConfig& config) {
  const TagListConfig& tags = config.apriltag.tag;
  if (tags.frames.size() != tags.ids.size()) {
    throw ConfigError("apriltag.tag.frames", "needs one frame per id (" + std::to_string(tags.ids.size()) + ")");
  }
  if (!tags.sizes.empty() && tags.sizes.size() != tags.ids.size()) {
    throw ConfigError("apriltag.tag.sizes", "needs one size per id (" + std::to_string(tags.ids.size()) + ") or none");
  }
  for (double s : tags.sizes) {
    if (!(s > 0)) throw ConfigError("apriltag.tag.sizes", "sizes must be positive");
  }
  std::set<int> ids(tags.ids.begin(), tags.ids.end());
  if (ids.size() != tags.ids.size()) throw ConfigError("apriltag.tag.ids", "an id is listed twice");
  const std::set<std::string> frames(tags.frames.begin(), tags.frames.end());
  std::set<std::string> objects{"table"};
  for (const TaggedObjectConfig& o : config.objects) objects.insert(o.name);
  bool table_tag = false;
  for (std::size_t i = 0; i < config.mounts.size(); ++i) {
    const TagMount& m = config.mounts[i];
    const std::string key = "mounts[" + std::to_string(i) + "]";
    if (!frames.count(m.frame)) throw ConfigError(key + ".frame", "'" + m.frame + "' is not one of apriltag.tag.frames");
    if (!objects.count(m.object)) throw ConfigError(key + ".object", "'" + m.object + "' is neither table nor one of objects");
    table_tag = table_tag || m.object == "table";
  }
  if (!table_tag) throw ConfigError("mounts", "no tag is mounted on the table: the camera could not be located");
  std::set<std::string> names;
  for (std::size_t i = 0; i < config.boxes.size(); ++i) {
    const BoxColorConfig& b = config.boxes[i];
    const std::string key = "boxes[" + std::to_string(i) + "]";
    if (b.name.empty() || !names.insert(b.name).second) throw ConfigError(key + ".name", "empty or repeated");
    for (double s : b.size) {
      if (!(s > 0)) throw ConfigError(key + ".size", "extents must be positive");
    }
    for (int c = 0; c < 3; ++c) {
      const int top = c == 0 ? 179 : 255;
      if (b.hsv_min[c] < 0 || b.hsv_min[c] > top || b.hsv_max[c] < 0 || b.hsv_max[c] > top) {
        throw ConfigError(key, "HSV bounds out of range (H 0..179, S and V 0..255)");
      }
      if (c > 0 && b.hsv_min[c] > b.hsv_max[c]) throw ConfigError(key, "S and V need hsv_min <= hsv_max");
    }
  }
}

PerceptionConfig load_perception_config(const std::string& path) {
  PerceptionConfig config = config::load_config_file<PerceptionConfig>(path);
  validate(config);
  return config;
}

}  // namespace stap::perception
