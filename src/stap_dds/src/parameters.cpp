#include "stap_dds/parameters.hpp"

namespace stap::dds {

namespace {

// Deep merge: keys of `over` replace those of `base`, recursively for mappings.
YAML::Node merge(const YAML::Node& base, const YAML::Node& over) {
  if (!base || base.IsNull()) return YAML::Clone(over);
  if (!over || over.IsNull()) return YAML::Clone(base);
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node merged = YAML::Clone(base);
  for (const auto& entry : over) {
    const std::string key = entry.first.Scalar();
    merged[key] = merge(merged[key], entry.second);
  }
  return merged;
}

YAML::Node section_parameters(const YAML::Node& root, const std::string& section, const std::string& file) {
  const YAML::Node node = root[section];
  if (!node) return YAML::Node();
  if (!node.IsMap()) throw stap::ConfigError(section, file + ": expected a mapping with a 'parameters' key");
  for (const auto& entry : node) {
    if (entry.first.Scalar() != "parameters") {
      throw stap::ConfigError(section + "." + entry.first.Scalar(),
                              file + ": unknown key (a component section holds only 'parameters')");
    }
  }
  return node["parameters"];
}

}  // namespace

YAML::Node read_parameter_file(const std::string& file, const std::string& component_name) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw stap::ConfigError("", "cannot read parameter file " + file + ": " + e.what());
  }
  if (root.IsNull()) return YAML::Node();
  if (!root.IsMap()) throw stap::ConfigError("", file + ": expected a mapping of component names");
  return merge(section_parameters(root, "/**", file), section_parameters(root, component_name, file));
}

}  // namespace stap::dds
