#pragma once

// Internal to the generated registry: builds a TypeEntry for one message type. Include after the generated
// yaml_codec.hpp so that the converters are declared.

#include <memory>
#include <type_traits>

#include "stap_interfaces/type_registry.hpp"

namespace stap_interfaces {

namespace detail {
template <class T, class = void>
struct has_header : std::false_type {};
template <class T>
struct has_header<T, std::void_t<decltype(std::declval<T&>().header().client_id())>> : std::true_type {};
}  // namespace detail

template <class T, class PubSubType>
TypeEntry make_entry(const char* name, bool is_request, bool is_reply) {
  TypeEntry entry;
  entry.name = name;
  entry.is_request = is_request;
  entry.is_reply = is_reply;
  entry.make_type_support = [] { return new PubSubType(); };
  entry.make_sample = [] { return std::static_pointer_cast<void>(std::make_shared<T>()); };
  entry.to_yaml = [](const void* sample) { return stap_interfaces::to_yaml(*static_cast<const T*>(sample)); };
  entry.from_yaml = [](const YAML::Node& node, void* sample) {
    stap_interfaces::from_yaml(node, *static_cast<T*>(sample));
  };
  if constexpr (detail::has_header<T>::value) {
    entry.set_header = [](void* sample, const std::string& client_id, uint64_t sequence_number) {
      auto& header = static_cast<T*>(sample)->header();
      header.client_id(client_id);
      header.sequence_number(sequence_number);
    };
    entry.get_header = [](const void* sample) {
      const auto& header = static_cast<const T*>(sample)->header();
      return std::make_pair(header.client_id(), static_cast<uint64_t>(header.sequence_number()));
    };
  }
  return entry;
}

}  // namespace stap_interfaces
