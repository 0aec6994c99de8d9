// Model files (models/<skill>/*.json and *.safetensors, what skill_server loads): the input is the manifest
// JSON, then a separator line, then the weights file. The weights' checksum in the manifest is replaced by
// the real one, so that the fuzzer reaches the tensor checks instead of stopping at the checksum. Refusals
// are stap::nn::FileFormatError and ModelMismatchError (a FailedPreconditionError).

#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"
#include "stap_core/errors.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/model_file.hpp"
#include "temp_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = stap::fuzz::split_parts(std::string_view(reinterpret_cast<const char*>(data), size), 2);
  std::string manifest = parts[0];
  const std::string weights = parts.size() > 1 ? parts[1] : std::string();
  const auto parsed = nlohmann::ordered_json::parse(manifest, nullptr, false);
  if (!parsed.is_discarded() && parsed.is_object() && parsed.contains("weights_fnv1a64")) {
    auto fixed = parsed;
    fixed["weights_fnv1a64"] = stap::nn::fnv1a64_hex(weights.data(), weights.size());
    manifest = fixed.dump();
  }
  stap::fuzz::write_scratch("model.json", manifest);
  stap::fuzz::write_scratch("model.safetensors", weights);
  const std::string stem = (stap::fuzz::scratch_dir() / "model").string();
  try {
    (void)stap::nn::read_manifest(stem);
    const stap::nn::LoadedModel model = stap::nn::load_model(stem, stap::nn::ModelExpectations{});
    for (const auto& [name, network] : model.networks) (void)model.network(name);
  } catch (const stap::nn::FileFormatError& e) {
    stap::fuzz::refused(e);
  } catch (const stap::FailedPreconditionError& e) {
    stap::fuzz::refused(e);
  }
  return 0;
}
