// Dataset shards (stap_data writes them, the dataset trainers read them): the input is the shard manifest
// JSON, a separator line, then the tensor file. The manifest's recorded size and checksum are replaced by
// the real ones so that the fuzzer reaches the tensor checks. Refusals are stap::nn::FileFormatError.

#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"
#include "stap_nn/dataset_shard.hpp"
#include "stap_nn/file_io.hpp"
#include "temp_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = stap::fuzz::split_parts(std::string_view(reinterpret_cast<const char*>(data), size), 2);
  std::string manifest = parts[0];
  const std::string tensors = parts.size() > 1 ? parts[1] : std::string();
  auto parsed = nlohmann::ordered_json::parse(manifest, nullptr, false);
  if (!parsed.is_discarded() && parsed.is_object() && parsed.contains("tensors") && parsed["tensors"].is_object()) {
    parsed["tensors"]["bytes"] = tensors.size();
    parsed["tensors"]["fnv1a64"] = stap::nn::fnv1a64_hex(tensors.data(), tensors.size());
    manifest = parsed.dump();
  }
  stap::fuzz::write_scratch("shard_00000.json", manifest);
  stap::fuzz::write_scratch("shard_00000.safetensors", tensors);
  const std::string stem = (stap::fuzz::scratch_dir() / "shard_00000").string();
  try {
    (void)stap::nn::dataset_shard_complete(stem);
    (void)stap::nn::read_dataset_shard_info(stem, "");
    const stap::nn::DatasetShard shard = stap::nn::read_dataset_shard(stem, "");
    (void)shard.samples.size();
  } catch (const stap::nn::FileFormatError& e) {
    stap::fuzz::refused(e);
  }
  return 0;
}
