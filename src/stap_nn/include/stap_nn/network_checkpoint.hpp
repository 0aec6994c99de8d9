#pragma once

/// @file
/// Pieces of the dataset trainers' checkpoints: a network's parameters and its Adam moments as safetensors
/// tensors under a prefix, and the comparison of a saved training config with the current one on resumption.

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stap_nn/adam.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/safetensors.hpp"

namespace stap::nn {

/// Views of <prefix>.parameters and, with an optimiser, <prefix>.adam.m and <prefix>.adam.v (the network and
/// optimiser must outlive the write).
void add_network_tensors(std::vector<TensorView>& tensors, const std::string& prefix, const MlpF& network,
                         const Adam<float>* adam);
/// Restores what add_network_tensors saved (the Adam step count comes from the caller's JSON state).
/// @throws FileFormatError naming the tensor on a missing tensor or a size mismatch.
void restore_network_tensors(const SafetensorsFile& file, const std::string& prefix, MlpF& network, Adam<float>* adam,
                             std::int64_t adam_steps);

/// One sentence per config key whose value differs ("'batch_size' is 128 there, 512 now"), keys in
/// `resumable` excepted.
std::vector<std::string> config_differences(const nlohmann::ordered_json& saved, const nlohmann::ordered_json& current,
                                            const std::set<std::string>& resumable);

/// @throws stap::FailedPreconditionError "cannot resume from <path>: <differences>" unless `differences` is empty.
void refuse_resumption(const std::string& path, const std::vector<std::string>& differences);

}  // namespace stap::nn
