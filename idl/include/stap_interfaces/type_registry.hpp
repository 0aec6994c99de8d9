#pragma once

/// Run-time access to every STAP message type by its DDS type name ("stap::msg::WorldState"): create a
/// TopicDataType and a sample, convert a sample to and from YAML, read and write a request's header.
/// This is what lets stapctl echo any topic and call any service without compile-time knowledge of the type.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace stap_interfaces {

struct TypeEntry {
  std::string name;
  bool is_request = false;  // has a header and no status
  bool is_reply = false;    // has a header and a status
  std::function<eprosima::fastdds::dds::TopicDataType*()> make_type_support;
  std::function<std::shared_ptr<void>()> make_sample;
  std::function<YAML::Node(const void*)> to_yaml;
  /// @throws YamlCodecError naming the offending key.
  std::function<void(const YAML::Node&, void*)> from_yaml;
  /// Only for requests and replies.
  std::function<void(void*, const std::string& client_id, uint64_t sequence_number)> set_header;
  std::function<std::pair<std::string, uint64_t>(const void*)> get_header;
};

const std::vector<TypeEntry>& all_types();

/// nullptr when the name is not a STAP type.
const TypeEntry* find_type(const std::string& dds_type_name);

}  // namespace stap_interfaces
