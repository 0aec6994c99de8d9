// The YAML codec of every STAP message (stapctl call/pub read requests as YAML): the first line of the input
// names the type ("stap::msg::PlanRequest"), the rest is the YAML document. Refusals are YAML::Exception
// (not YAML at all) or stap_interfaces::YamlCodecError naming the key.

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "fuzz_support.hpp"
#include "stap_interfaces/type_registry.hpp"
#include "stap_interfaces/yaml_codec_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = input.find('\n');
  if (newline == std::string_view::npos) return 0;
  const stap_interfaces::TypeEntry* entry = stap_interfaces::find_type(std::string(input.substr(0, newline)));
  if (entry == nullptr) return 0;
  YAML::Node node;
  try {
    node = YAML::Load(std::string(input.substr(newline + 1)));
  } catch (const YAML::Exception& e) {
    stap::fuzz::refused(e);
    return 0;
  }
  std::shared_ptr<void> sample = entry->make_sample();
  try {
    entry->from_yaml(node, sample.get());
  } catch (const stap_interfaces::YamlCodecError& e) {
    stap::fuzz::refused(e);
    return 0;
  }
  // A sample the codec accepted must convert back and be accepted again.
  const YAML::Node back = entry->to_yaml(sample.get());
  std::shared_ptr<void> again = entry->make_sample();
  entry->from_yaml(back, again.get());
  return 0;
}
