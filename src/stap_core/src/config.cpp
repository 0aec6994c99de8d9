#include "stap_core/config.hpp"

namespace stap::config {

namespace {
std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}
}  // namespace

std::string Range::to_string() const {
  if (min && max) return "in [" + format_number(*min) + ", " + format_number(*max) + "]";
  if (min) return ">= " + format_number(*min);
  if (max) return "<= " + format_number(*max);
  return "any";
}

std::string Choices::to_string() const {
  std::string out = "one of {";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + values[i];
  return out + "}";
}

void YamlReader::reject_unknown_keys() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& entry : node_) {
    // A key that is a mapping or a list (`? [a, b]: 1`) has no name to look up (found by src/stap_fuzz/targets).
    if (!entry.first.IsScalar()) {
      throw ConfigError(path_, "a key must be a name, got " + detail::describe_node(entry.first));
    }
    const std::string key = entry.first.Scalar();
    if (known_.count(key) == 0) {
      std::string known;
      for (const auto& k : known_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(detail::join_path(path_, key), "unknown key (known keys: " + known + ")");
    }
  }
}

namespace detail {

std::string join_path(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

std::string describe_node(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  return "a mapping";
}

void check_range(const std::string& path, double value, const FieldSpec& spec) {
  if (!spec.range) return;
  if ((spec.range->min && value < *spec.range->min) || (spec.range->max && value > *spec.range->max)) {
    throw ConfigError(path, "value " + format_number(value) + " out of range: must be " + spec.range->to_string());
  }
}

void check_choice(const std::string& path, const std::string& value, const FieldSpec& spec) {
  if (!spec.choices) return;
  for (const auto& allowed : spec.choices->values) {
    if (allowed == value) return;
  }
  throw ConfigError(path, "'" + value + "' is not allowed: must be " + spec.choices->to_string());
}

}  // namespace detail
}  // namespace stap::config
