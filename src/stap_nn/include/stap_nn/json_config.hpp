#pragma once

/// @file
/// Config structs (stap_core/config.hpp's serialize visitor) as JSON objects, in field order: the training
/// config in manifests and the run identity that checkpoints compare on resumption.

#include <string>
#include <type_traits>

#include "stap_core/config.hpp"
#include "stap_nn/json_values.hpp"

namespace stap::nn {

template <class T>
Json config_to_json(const T& config);

namespace detail {

/// The serialize visitor that writes each field into a JSON object.
class JsonConfigWriter {
 public:
  template <class T, class... Spec>
  void field(const char* name, const T& value, Spec&&...) {
    json_[name] = encode(value);
  }
  const Json& json() const { return json_; }

  template <class T>
  static Json encode(const T& value) {
    if constexpr (config::detail::is_struct_v<T>) {
      return config_to_json(value);
    } else if constexpr (config::detail::is_vector<T>::value || config::detail::is_array<T>::value) {
      Json list = Json::array();
      for (const auto& item : value) list.push_back(encode(item));
      return list;
    } else if constexpr (std::is_same_v<T, bool>) {
      return Json(value);
    } else if constexpr (std::is_integral_v<T>) {
      return Json(static_cast<std::int64_t>(value));
    } else if constexpr (std::is_floating_point_v<T>) {
      return Json(static_cast<double>(value));
    } else {
      return Json(std::string(value));
    }
  }

 private:
  Json json_ = Json::object();
};

}  // namespace detail

template <class T>
Json config_to_json(const T& config) {
  T copy = config;  // serialize() is non-const: the same visitor list reads and writes
  detail::JsonConfigWriter writer;
  copy.serialize(writer);
  return writer.json();
}

}  // namespace stap::nn
