#pragma once

// Building blocks of the generated YAML converters. Include after the generated declarations
// (stap_interfaces/yaml_codec.hpp) so that the templates below see every to_yaml/from_yaml overload.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "stap_interfaces/yaml_codec_error.hpp"

namespace stap_interfaces {

namespace detail {
template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_array : std::false_type {};
template <class T, std::size_t N>
struct is_array<std::array<T, N>> : std::true_type {};
}  // namespace detail

inline std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

inline std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  return "a mapping";
}

/// Throws unless `node` is a mapping (or empty) whose keys are all in `known`.
void expect_map(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> known);

template <class T>
YAML::Node encode(const T& value) {
  if constexpr (std::is_enum_v<T>) {
    return YAML::Node(std::string(to_string(value)));
  } else if constexpr (std::is_same_v<T, uint8_t> || std::is_same_v<T, char>) {
    return YAML::Node(static_cast<int>(value));
  } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
    return YAML::Node(value);
  } else if constexpr (detail::is_vector<T>::value || detail::is_array<T>::value) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& item : value) list.push_back(encode(item));
    return list;
  } else {
    return to_yaml(value);
  }
}

template <class T>
void decode(const YAML::Node& node, T& out, const std::string& path) {
  if constexpr (std::is_enum_v<T>) {
    if (!node.IsScalar()) throw YamlCodecError(path, "expected an enumerator, got " + describe(node));
    from_string(node.Scalar(), out, path);
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, out)) {
      throw YamlCodecError(path, "expected a boolean, got " + describe(node));
    }
  } else if constexpr (std::is_integral_v<T>) {
    long long wide = 0;
    if (!node.IsScalar() || node.Scalar().find_first_of(".eE") != std::string::npos ||
        !YAML::convert<long long>::decode(node, wide)) {
      throw YamlCodecError(path, "expected an integer, got " + describe(node));
    }
    if (wide < static_cast<long long>(std::numeric_limits<T>::lowest()) ||
        (wide > 0 && static_cast<unsigned long long>(wide) > std::numeric_limits<T>::max())) {
      throw YamlCodecError(path, "integer " + node.Scalar() + " does not fit the field");
    }
    out = static_cast<T>(wide);
  } else if constexpr (std::is_floating_point_v<T>) {
    // Non-finite values are allowed through here: servers must see them to reject them with a reason.
    if (!node.IsScalar() || !YAML::convert<T>::decode(node, out)) {
      throw YamlCodecError(path, "expected a number, got " + describe(node));
    }
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!node.IsScalar()) throw YamlCodecError(path, "expected a string, got " + describe(node));
    out = node.Scalar();
  } else if constexpr (detail::is_vector<T>::value) {
    if (!node.IsSequence()) throw YamlCodecError(path, "expected a list, got " + describe(node));
    out.resize(node.size());
    for (std::size_t i = 0; i < node.size(); ++i) decode(node[i], out[i], path + "[" + std::to_string(i) + "]");
  } else if constexpr (detail::is_array<T>::value) {
    if (!node.IsSequence() || node.size() != out.size()) {
      throw YamlCodecError(path, "expected a list of " + std::to_string(out.size()) + ", got " + describe(node));
    }
    for (std::size_t i = 0; i < node.size(); ++i) decode(node[i], out[i], path + "[" + std::to_string(i) + "]");
  } else {
    from_yaml(node, out, path);
  }
}

}  // namespace stap_interfaces
