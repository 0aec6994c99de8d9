// Replay buffers (saved by SAC training, embedded in its checkpoints): the input is the buffer file, loaded
// as training resumes it. Refusals are stap::nn::FileFormatError.

#include "fuzz_support.hpp"
#include "stap_nn/replay_buffer.hpp"
#include "temp_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = stap::fuzz::write_scratch("replay.safetensors",
                                              std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    stap::nn::Json description;
    const stap::nn::ReplayBuffer buffer = stap::nn::ReplayBuffer::load(path.string(), &description);
    (void)buffer.size();
  } catch (const stap::nn::FileFormatError& e) {
    stap::fuzz::refused(e);
  }
  return 0;
}
