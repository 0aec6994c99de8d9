// Raw CDR on every request topic: the first line of the input names the request type
// ("stap::msg::SetStateRequest"), the rest is the serialized payload a DataReader would hand the type support
// (encapsulation header first). The type support decodes it, wrapped as stap_dds wraps every topic's type
// (stap_dds/checked_type_support.hpp); a decoded sample is then written back out as CDR and as YAML (what
// stapctl echo does with it).

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <memory>
#include <string>

#include "fuzz_support.hpp"
#include "stap_dds/checked_type_support.hpp"
#include "stap_interfaces/type_registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = input.find('\n');
  if (newline == std::string_view::npos) return 0;
  const stap_interfaces::TypeEntry* entry = stap_interfaces::find_type(std::string(input.substr(0, newline)));
  if (entry == nullptr || !entry->is_request) return 0;
  const std::string_view bytes = input.substr(newline + 1);

  const eprosima::fastdds::dds::TypeSupport type =
      stap::dds::checked(eprosima::fastdds::dds::TypeSupport(entry->make_type_support()));
  std::shared_ptr<void> sample = entry->make_sample();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  if (!type->deserialize(&payload, sample.get())) {
    stap::fuzz::refused("the type support refused the CDR payload");
    return 0;
  }

  // What a server reads from the header, and what tools print.
  (void)entry->get_header(sample.get());
  (void)entry->to_yaml(sample.get());
  eprosima::fastrtps::rtps::SerializedPayload_t out(type->getSerializedSizeProvider(sample.get())());
  if (!type->serialize(sample.get(), &out)) __builtin_trap();  // a decoded sample must encode again
  return 0;
}
