// Safetensors files (every model, checkpoint, replay buffer and dataset shard): the input is the file.
// Refusals are stap::nn::FileFormatError saying what is wrong; an accepted file's tensors are read back.

#include "fuzz_support.hpp"
#include "stap_nn/safetensors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto file = stap::nn::SafetensorsFile::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    for (const std::string& name : file.tensor_names()) {
      const auto& entry = file.entry(name);
      if (entry.dtype == stap::nn::DType::kF32) {
        if (file.floats(name).size() * 4 != entry.bytes) __builtin_trap();
      }
      (void)file.data(name);
    }
  } catch (const stap::nn::FileFormatError& e) {
    stap::fuzz::refused(e);
  }
  return 0;
}
