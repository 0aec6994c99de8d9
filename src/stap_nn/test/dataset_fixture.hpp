#pragma once

// Synthetic dataset shards for the tests: random normalised states with 3..6 objects (2 of them arguments)
// and a separable success rule that only looks at the first argument row and the action, so it survives
// the shuffle of the other objects: success ⇔ a₀ > x(argument 1) (feature 12 of the dynamics state).

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "stap_nn/dataset_shard.hpp"
#include "stap_nn/random.hpp"

namespace stap::nn::test {

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("stap_nn_dataset_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string path() const { return path_.string(); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

inline DatasetShardInfo synthetic_info(const std::string& primitive, std::uint32_t index = 0) {
  DatasetShardInfo info;
  info.primitive = primitive;
  info.shard_index = index;
  info.seed = 1000 + index;
  info.environment.skill = primitive;
  info.environment.simulator_preset = "test";
  info.symbolic_states = {"on(red_box, table)", "on(red_box, table) on(blue_box, table)"};
  info.calls = {primitive + "(red_box, table)", primitive + "(blue_box, table)", primitive + "(red_box, blue_box)"};
  info.call_symbolic_state = {0, 1, 1};
  info.failure_reasons = {"none", "collision", "out_of_workspace"};
  info.generator = {{"kind", "synthetic"}, {"samples", 0}};
  return info;
}

/// The rule the synthetic labels follow.
inline bool synthetic_success(const StateVector& state, const ActionVector& action) { return action(0) > state(12); }

/// `count` samples, deterministic for `seed`; scene seeds are distinct per sample.
inline std::vector<DatasetSample> synthetic_samples(std::size_t count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<DatasetSample> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    DatasetSample& s = out[i];
    Transition& t = s.transition;
    t.num_object_rows = 3 + static_cast<int>(uniform_index(rng, 4));
    t.num_argument_rows = 2;
    t.state.setZero();
    for (int k = 0; k < (t.num_object_rows + 1) * kObjectFeatures; ++k) {
      t.state(k) = static_cast<float>(uniform(rng, -0.4, 0.4));
    }
    for (int a = 0; a < kActionDimension; ++a) t.action(a) = static_cast<float>(uniform(rng, -1, 1));
    const bool ok = synthetic_success(t.state, t.action);
    t.reward = ok ? 1.0f : 0.0f;
    t.next_state = t.state;
    // A success moves the first argument by the action (what a dynamics model would learn).
    if (ok) t.next_state(12) += 0.1f * t.action(1);
    s.call = static_cast<std::uint32_t>(uniform_index(rng, 3));
    s.scene_seed = derive_seed(seed, 3, i);
    s.failure = ok ? 0 : static_cast<std::uint8_t>(1 + uniform_index(rng, 2));
  }
  return out;
}

/// Writes `shards` shards of `per_shard` samples into <dir>/<primitive>/ (creating it); returns the stems.
inline std::vector<std::string> write_synthetic_dataset(const std::string& dir, const std::string& primitive,
                                                        int shards, std::size_t per_shard, std::uint64_t seed) {
  std::filesystem::create_directories(std::filesystem::path(dir) / primitive);
  std::vector<std::string> stems;
  for (int k = 0; k < shards; ++k) {
    const std::string stem = dataset_shard_stem(dir, primitive, static_cast<std::uint32_t>(k));
    write_dataset_shard(stem, synthetic_info(primitive, static_cast<std::uint32_t>(k)),
                        synthetic_samples(per_shard, derive_seed(seed, 11, static_cast<std::uint64_t>(k))));
    stems.push_back(stem);
  }
  return stems;
}

}  // namespace stap::nn::test
