#include "stap_nn/critic_data.hpp"

#include "stap_core/errors.hpp"
#include "stap_nn/random.hpp"

namespace stap::nn {

CriticDataset critic_dataset(const ReplayBuffer& buffer, Eigen::Index count, std::uint64_t seed) {
  if (count < 1) throw InvalidArgumentError("critic dataset: count must be ≥ 1");
  Rng rng(seed);
  SacBatch batch;
  buffer.sample(static_cast<int>(count), rng, /*shuffle_other_objects=*/true, batch);
  CriticDataset d;
  d.inputs.resize(count, kStateDimension + kActionDimension);
  d.inputs.leftCols(kStateDimension) = batch.states;
  d.inputs.rightCols(kActionDimension) = batch.actions;
  d.rewards = batch.rewards;
  return d;
}

}  // namespace stap::nn
