#include "stap_nn/network_checkpoint.hpp"

#include "stap_core/errors.hpp"

namespace stap::nn {

void add_network_tensors(std::vector<TensorView>& tensors, const std::string& prefix, const MlpF& network,
                         const Adam<float>* adam) {
  const auto n = static_cast<std::int64_t>(network.num_parameters());
  tensors.push_back({prefix + ".parameters", DType::kF32, {n}, network.parameters().data()});
  if (adam) {
    tensors.push_back({prefix + ".adam.m", DType::kF32, {n}, adam->first_moment().data()});
    tensors.push_back({prefix + ".adam.v", DType::kF32, {n}, adam->second_moment().data()});
  }
}

void restore_network_tensors(const SafetensorsFile& file, const std::string& prefix, MlpF& network, Adam<float>* adam,
                             std::int64_t adam_steps) {
  const auto n = static_cast<std::int64_t>(network.num_parameters());
  file.copy_to(prefix + ".parameters", DType::kF32, {n}, network.parameters().data());
  if (adam) {
    VectorF m(n), v(n);
    file.copy_to(prefix + ".adam.m", DType::kF32, {n}, m.data());
    file.copy_to(prefix + ".adam.v", DType::kF32, {n}, v.data());
    adam->set_state(adam_steps, m, v);
  }
}

std::vector<std::string> config_differences(const nlohmann::ordered_json& saved, const nlohmann::ordered_json& current,
                                            const std::set<std::string>& resumable) {
  std::vector<std::string> out;
  for (const auto& [key, value] : current.items()) {
    if (resumable.count(key)) continue;
    const auto old = saved.find(key);
    if (old == saved.end() || *old != value) {
      out.push_back("'" + key + "' is " + (old == saved.end() ? std::string("missing") : old->dump()) + " there, " +
                    value.dump() + " now");
    }
  }
  return out;
}

void refuse_resumption(const std::string& path, const std::vector<std::string>& differences) {
  if (differences.empty()) return;
  std::string message = "cannot resume from " + path + ": ";
  for (std::size_t i = 0; i < differences.size(); ++i) message += (i ? "; " : "") + differences[i];
  throw FailedPreconditionError(message);
}

}  // namespace stap::nn
