#include "stap_nn/skill_dataset.hpp"

#include <algorithm>
#include <cstring>

#include "stap_core/errors.hpp"
#include "stap_core/policy_state.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/model_file.hpp"

namespace stap::nn {

namespace {

constexpr int S = kStateDimension;
constexpr int A = kActionDimension;

std::string describe(const SkillEnvironmentInfo& e) {
  return "skill '" + e.skill + "', layout '" + e.state_layout + "', normalisation " +
         normalization_name(e.normalization) + ", preset '" + e.simulator_preset + "'";
}

bool same_environment(const SkillEnvironmentInfo& a, const SkillEnvironmentInfo& b) {
  return a.skill == b.skill && a.state_layout == b.state_layout && a.simulator_preset == b.simulator_preset &&
         same_normalization(a.normalization, b.normalization);
}

// Appends one shard's samples (up to `room`) to `d`, rows [at, at + taken).
Eigen::Index append(SkillDataset& d, const DatasetShard& shard, Eigen::Index at, Eigen::Index room, bool next) {
  const Eigen::Index n = std::min<Eigen::Index>(room, static_cast<Eigen::Index>(shard.samples.size()));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Transition& t = shard.samples[static_cast<std::size_t>(i)].transition;
    d.states.row(at + i) = t.state;
    if (next) d.next_states.row(at + i) = t.next_state;
    d.actions.row(at + i) = t.action;
    d.rewards(at + i) = t.reward;
    d.num_object_rows[static_cast<std::size_t>(at + i)] = static_cast<std::uint8_t>(t.num_object_rows);
    d.num_argument_rows[static_cast<std::size_t>(at + i)] = static_cast<std::uint8_t>(t.num_argument_rows);
    d.scene_seeds[static_cast<std::size_t>(at + i)] = shard.samples[static_cast<std::size_t>(i)].scene_seed;
  }
  return n;
}

void resize(SkillDataset& d, Eigen::Index n, bool next) {
  d.states.resize(n, S);
  d.next_states.resize(next ? n : 0, S);
  d.actions.resize(n, A);
  d.rewards.resize(n);
  d.num_object_rows.resize(static_cast<std::size_t>(n));
  d.num_argument_rows.resize(static_cast<std::size_t>(n));
  d.scene_seeds.resize(static_cast<std::size_t>(n));
}

void conservative_resize(SkillDataset& d, Eigen::Index n) {
  d.states.conservativeResize(n, S);
  if (d.next_states.rows() > 0) d.next_states.conservativeResize(n, S);
  d.actions.conservativeResize(n, A);
  d.rewards.conservativeResize(n);
  d.num_object_rows.resize(static_cast<std::size_t>(n));
  d.num_argument_rows.resize(static_cast<std::size_t>(n));
  d.scene_seeds.resize(static_cast<std::size_t>(n));
}

// Row k of the policy state of sample p into `out` (96 floats).
void policy_state_into(const SkillDataset& d, Eigen::Index p, Rng* rng, std::vector<int>& arguments, float* out) {
  const int objects = d.num_object_rows[static_cast<std::size_t>(p)];
  const int args = d.num_argument_rows[static_cast<std::size_t>(p)];
  const float* state = d.states.row(p).data();
  if (rng == nullptr) {
    std::memcpy(out, state, S * sizeof(float));
    return;
  }
  arguments.resize(static_cast<std::size_t>(args));
  for (int k = 0; k < args; ++k) arguments[static_cast<std::size_t>(k)] = k + 1;
  const std::vector<int> order = policy_row_order(objects, arguments, rng);
  for (int k = 0; k < kMaxObjects; ++k) {
    std::memcpy(out + k * kObjectFeatures, state + order[static_cast<std::size_t>(k)] * kObjectFeatures,
                kObjectFeatures * sizeof(float));
  }
}

}  // namespace

Eigen::Index SkillDataset::successes() const {
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < rewards.size(); ++i) n += rewards(i) == 1.0f;
  return n;
}

SkillDataset skill_dataset_from_shards(const std::vector<DatasetShard>& shards, bool with_next_states) {
  SkillDataset d;
  Eigen::Index total = 0;
  for (const DatasetShard& s : shards) total += static_cast<Eigen::Index>(s.samples.size());
  resize(d, total, with_next_states);
  Eigen::Index at = 0;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    if (k == 0) d.environment = shards[k].info.environment;
    if (!same_environment(d.environment, shards[k].info.environment)) {
      throw FileFormatError("dataset shard " + std::to_string(shards[k].info.shard_index) + " describes " +
                            describe(shards[k].info.environment) + ", the first shard " + describe(d.environment));
    }
    at += append(d, shards[k], at, total - at, with_next_states);
  }
  return d;
}

SkillDataset load_skill_dataset(const std::string& data_dir, const std::string& primitive, bool with_next_states,
                                Eigen::Index max_samples) {
  const std::vector<std::string> stems = list_dataset_shards(data_dir, primitive);
  if (stems.empty()) throw FileFormatError(data_dir + "/" + primitive + ": no dataset shards");
  // The arrays grow geometrically: one shard is read at a time, so the peak is the dataset plus one shard.
  Eigen::Index total = 0;
  SkillDataset d;
  std::vector<DatasetShard> one(1);
  Eigen::Index at = 0;
  for (const std::string& stem : stems) {
    if (max_samples > 0 && at >= max_samples) break;
    one[0] = read_dataset_shard(stem, primitive);
    if (d.shards.empty()) d.environment = one[0].info.environment;
    if (!same_environment(d.environment, one[0].info.environment)) {
      throw FileFormatError(stem + ".json: describes " + describe(one[0].info.environment) + ", but " +
                            d.shards.front() + " describes " + describe(d.environment));
    }
    const auto n = static_cast<Eigen::Index>(one[0].samples.size());
    const Eigen::Index room = max_samples > 0 ? std::min(n, max_samples - at) : n;
    if (at + room > total) {
      total = std::max(at + room, 2 * total);
      if (d.shards.empty()) {
        resize(d, total, with_next_states);
      } else {
        conservative_resize(d, total);
      }
    }
    at += append(d, one[0], at, room, with_next_states);
    d.shards.push_back(stem);
  }
  conservative_resize(d, at);
  return d;
}

bool is_validation_scene(std::uint64_t scene_seed, double validation_fraction, std::uint64_t salt) {
  const std::uint64_t h = derive_seed(scene_seed, salt, 0);
  return static_cast<double>(h >> 11) * 0x1.0p-53 < validation_fraction;
}

DatasetSplit split_by_scene(const SkillDataset& data, double validation_fraction, std::uint64_t salt) {
  if (!(validation_fraction >= 0.0 && validation_fraction < 1.0)) {
    throw InvalidArgumentError("validation fraction " + std::to_string(validation_fraction) + " is outside [0, 1)");
  }
  DatasetSplit split;
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    (is_validation_scene(data.scene_seeds[static_cast<std::size_t>(i)], validation_fraction, salt) ? split.validation
                                                                                                      : split.train)
        .push_back(i);
  }
  return split;
}

void encode_critic_batch(const SkillDataset& data, const std::vector<Eigen::Index>& indices, std::size_t begin,
                         std::size_t rows, Rng* rng, MatrixF& inputs, MatrixF& rewards) {
  inputs.resize(static_cast<Eigen::Index>(rows), S + A);
  rewards.resize(static_cast<Eigen::Index>(rows), 1);
  std::vector<int> arguments;
  for (std::size_t r = 0; r < rows; ++r) {
    const Eigen::Index p = indices[begin + r];
    const auto row = static_cast<Eigen::Index>(r);
    policy_state_into(data, p, rng, arguments, inputs.row(row).data());
    std::memcpy(inputs.row(row).data() + S, data.actions.row(p).data(), A * sizeof(float));
    rewards(row, 0) = data.rewards(p);
  }
}

void encode_policy_batch(const SkillDataset& data, const std::vector<Eigen::Index>& indices, std::size_t begin,
                         std::size_t rows, Rng* rng, MatrixF& states) {
  states.resize(static_cast<Eigen::Index>(rows), S);
  std::vector<int> arguments;
  for (std::size_t r = 0; r < rows; ++r) {
    policy_state_into(data, indices[begin + r], rng, arguments, states.row(static_cast<Eigen::Index>(r)).data());
  }
}

ReplayBuffer successful_transitions(const SkillDataset& data) {
  if (data.next_states.rows() != data.size()) {
    throw InvalidArgumentError("successful_transitions: the dataset was loaded without next states");
  }
  const Eigen::Index n = data.successes();
  if (n == 0) throw InvalidArgumentError("successful_transitions: the dataset holds no successful transition");
  ReplayBuffer buffer(static_cast<std::size_t>(n));
  Transition t;
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    if (data.rewards(i) != 1.0f) continue;
    t.state = data.states.row(i);
    t.next_state = data.next_states.row(i);
    t.action = data.actions.row(i);
    t.reward = 1.0f;
    t.num_object_rows = data.num_object_rows[static_cast<std::size_t>(i)];
    t.num_argument_rows = data.num_argument_rows[static_cast<std::size_t>(i)];
    buffer.add(t);
  }
  return buffer;
}

std::vector<Eigen::Index> permutation(Eigen::Index n, std::uint64_t seed) {
  std::vector<Eigen::Index> p(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = i;
  Rng rng(seed);
  for (Eigen::Index i = n - 1; i > 0; --i) {
    const auto j = static_cast<Eigen::Index>(uniform_index(rng, static_cast<std::uint64_t>(i + 1)));
    std::swap(p[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(j)]);
  }
  return p;
}

}  // namespace stap::nn
