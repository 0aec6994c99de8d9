#include "stap_interfaces/type_registry.hpp"

#include "stap_interfaces/yaml_codec.hpp"
#include "stap_interfaces/yaml_codec_support.hpp"

namespace stap_interfaces {

void expect_map(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> known) {
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) throw YamlCodecError(path, "expected a mapping, got " + describe(node));
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    bool found = false;
    for (const char* k : known) found = found || key == k;
    if (!found) {
      std::string names;
      for (const char* k : known) names += (names.empty() ? "" : ", ") + std::string(k);
      throw YamlCodecError(join(path, key), "unknown field (fields: " + names + ")");
    }
  }
}

const TypeEntry* find_type(const std::string& dds_type_name) {
  for (const auto& entry : all_types()) {
    if (entry.name == dds_type_name) return &entry;
  }
  return nullptr;
}

}  // namespace stap_interfaces
