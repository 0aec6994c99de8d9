#include "stap_nn/replay_buffer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "stap_core/errors.hpp"
#include "stap_core/policy_state.hpp"

namespace stap::nn {

namespace {
constexpr const char* kReplayFormat = "stap.replay_buffer";
constexpr int kReplayVersion = 1;
constexpr std::size_t S = kStateDimension;
constexpr std::size_t A = kActionDimension;
}  // namespace

bool operator==(const Transition& a, const Transition& b) {
  return a.state == b.state && a.action == b.action && a.reward == b.reward && a.next_state == b.next_state &&
         a.num_object_rows == b.num_object_rows && a.num_argument_rows == b.num_argument_rows;
}

ReplayBuffer::ReplayBuffer(std::size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw InvalidArgumentError("ReplayBuffer: capacity must be positive");
}

std::size_t ReplayBuffer::physical(std::size_t i) const {
  return size_ < capacity_ ? i : (next_ + i) % capacity_;
}

void ReplayBuffer::add(const Transition& t) {
  if (t.num_object_rows < 0 || t.num_object_rows >= kMaxObjects || t.num_argument_rows < 0 ||
      t.num_argument_rows > t.num_object_rows) {
    throw InvalidArgumentError("ReplayBuffer: bad row counts (" + std::to_string(t.num_object_rows) + " objects, " +
                               std::to_string(t.num_argument_rows) + " arguments)");
  }
  std::size_t slot;
  if (size_ < capacity_) {
    slot = size_++;
    states_.resize(size_ * S);
    next_states_.resize(size_ * S);
    actions_.resize(size_ * A);
    rewards_.resize(size_);
    num_object_rows_.resize(size_);
    num_argument_rows_.resize(size_);
  } else {
    slot = next_;
    next_ = (next_ + 1) % capacity_;
  }
  std::memcpy(&states_[slot * S], t.state.data(), S * sizeof(float));
  std::memcpy(&next_states_[slot * S], t.next_state.data(), S * sizeof(float));
  std::memcpy(&actions_[slot * A], t.action.data(), A * sizeof(float));
  rewards_[slot] = t.reward;
  num_object_rows_[slot] = static_cast<std::uint8_t>(t.num_object_rows);
  num_argument_rows_[slot] = static_cast<std::uint8_t>(t.num_argument_rows);
}

Transition ReplayBuffer::at(std::size_t i) const {
  if (i >= size_) throw std::out_of_range("ReplayBuffer::at(" + std::to_string(i) + "), size " + std::to_string(size_));
  const std::size_t p = physical(i);
  Transition t;
  std::memcpy(t.state.data(), &states_[p * S], S * sizeof(float));
  std::memcpy(t.next_state.data(), &next_states_[p * S], S * sizeof(float));
  std::memcpy(t.action.data(), &actions_[p * A], A * sizeof(float));
  t.reward = rewards_[p];
  t.num_object_rows = num_object_rows_[p];
  t.num_argument_rows = num_argument_rows_[p];
  return t;
}

void ReplayBuffer::sample(int batch, Rng& rng, bool shuffle_other_objects, SacBatch& out) const {
  if (size_ == 0) throw FailedPreconditionError("ReplayBuffer: cannot sample from an empty buffer");
  if (batch <= 0) throw InvalidArgumentError("ReplayBuffer: batch must be positive");
  out.states.resize(batch, kStateDimension);
  out.actions.resize(batch, kActionDimension);
  out.rewards.resize(batch, 1);
  std::vector<int> arguments;
  for (int b = 0; b < batch; ++b) {
    // Every physical slot below size_ holds a transition, so uniform over slots is uniform over transitions.
    const std::size_t p = static_cast<std::size_t>(uniform_index(rng, size_));
    const float* state = &states_[p * S];
    float* row = out.states.row(b).data();
    if (shuffle_other_objects) {
      const int objects = num_object_rows_[p], args = num_argument_rows_[p];
      arguments.resize(static_cast<std::size_t>(args));
      for (int k = 0; k < args; ++k) arguments[static_cast<std::size_t>(k)] = k + 1;
      const std::vector<int> order = policy_row_order(objects, arguments, &rng);
      for (int k = 0; k < kMaxObjects; ++k) {
        std::memcpy(row + k * kObjectFeatures, state + order[static_cast<std::size_t>(k)] * kObjectFeatures,
                    kObjectFeatures * sizeof(float));
      }
    } else {
      std::memcpy(row, state, S * sizeof(float));
    }
    std::memcpy(out.actions.row(b).data(), &actions_[p * A], A * sizeof(float));
    out.rewards(b, 0) = rewards_[p];
  }
}

std::vector<TensorView> ReplayBuffer::tensor_views(const std::string& prefix) const {
  const auto n = static_cast<std::int64_t>(size_);
  return {
      {prefix + "state", DType::kF32, {n, static_cast<std::int64_t>(S)}, states_.data()},
      {prefix + "next_state", DType::kF32, {n, static_cast<std::int64_t>(S)}, next_states_.data()},
      {prefix + "action", DType::kF32, {n, static_cast<std::int64_t>(A)}, actions_.data()},
      {prefix + "reward", DType::kF32, {n}, rewards_.data()},
      {prefix + "num_object_rows", DType::kU8, {n}, num_object_rows_.data()},
      {prefix + "num_argument_rows", DType::kU8, {n}, num_argument_rows_.data()},
  };
}

std::map<std::string, std::string> ReplayBuffer::metadata(const std::string& prefix) const {
  Json j = Json::object();
  j["format"] = kReplayFormat;
  j["version"] = kReplayVersion;
  j["capacity"] = capacity_;
  j["size"] = size_;
  j["next"] = next_;
  j["state_order"] = "dynamics";
  return {{prefix + "ring", j.dump()}};
}

ReplayBuffer ReplayBuffer::from_file(const SafetensorsFile& file, const std::string& prefix) {
  Json ring;
  std::size_t capacity = 0, size = 0, next = 0;
  try {
    ring = Json::parse(file.metadata(prefix + "ring"));
    if (ring.at("format").get<std::string>() != kReplayFormat || json_int(ring.at("version")) != kReplayVersion) {
      throw FileFormatError("unsupported replay buffer format " + ring.dump());
    }
    capacity = static_cast<std::size_t>(json_int(ring.at("capacity")));
    size = static_cast<std::size_t>(json_int(ring.at("size")));
    next = static_cast<std::size_t>(json_int(ring.at("next")));
  } catch (const Json::exception& e) {
    throw FileFormatError(file.name() + ": replay buffer metadata: " + e.what());
  }
  if (capacity == 0 || size > capacity || next >= capacity || (size < capacity && next != 0)) {
    throw FileFormatError(file.name() + ": inconsistent replay buffer ring " + ring.dump());
  }
  ReplayBuffer buffer(capacity);
  buffer.size_ = size;
  buffer.next_ = next;
  const auto n = static_cast<std::int64_t>(size);
  buffer.states_.resize(size * S);
  buffer.next_states_.resize(size * S);
  buffer.actions_.resize(size * A);
  buffer.rewards_.resize(size);
  buffer.num_object_rows_.resize(size);
  buffer.num_argument_rows_.resize(size);
  file.copy_to(prefix + "state", DType::kF32, {n, static_cast<std::int64_t>(S)}, buffer.states_.data());
  file.copy_to(prefix + "next_state", DType::kF32, {n, static_cast<std::int64_t>(S)}, buffer.next_states_.data());
  file.copy_to(prefix + "action", DType::kF32, {n, static_cast<std::int64_t>(A)}, buffer.actions_.data());
  file.copy_to(prefix + "reward", DType::kF32, {n}, buffer.rewards_.data());
  file.copy_to(prefix + "num_object_rows", DType::kU8, {n}, buffer.num_object_rows_.data());
  file.copy_to(prefix + "num_argument_rows", DType::kU8, {n}, buffer.num_argument_rows_.data());
  for (std::size_t i = 0; i < size; ++i) {
    if (buffer.num_object_rows_[i] >= kMaxObjects || buffer.num_argument_rows_[i] > buffer.num_object_rows_[i]) {
      throw FileFormatError(file.name() + ": replay buffer transition " + std::to_string(i) + " has bad row counts");
    }
  }
  return buffer;
}

void ReplayBuffer::save(const std::string& path, const Json& description) const {
  auto meta = metadata();
  meta["format"] = kReplayFormat;
  meta["description"] = description.dump();
  write_safetensors(path, tensor_views(), meta);
}

ReplayBuffer ReplayBuffer::load(const std::string& path, Json* description) {
  const SafetensorsFile file = SafetensorsFile::read(path);
  auto it = file.metadata().find("format");
  if (it == file.metadata().end() || it->second != kReplayFormat) {
    throw FileFormatError(path + ": not a replay buffer file (metadata format is not '" + kReplayFormat + "')");
  }
  ReplayBuffer buffer = from_file(file);
  if (description) {
    try {
      *description = Json::parse(file.metadata("description"));
    } catch (const Json::exception& e) {  // parse_error, or out_of_range for a number that overflows
      throw FileFormatError(path + ": replay buffer description: " + e.what());
    }
  }
  return buffer;
}

bool ReplayBuffer::operator==(const ReplayBuffer& o) const {
  return capacity_ == o.capacity_ && size_ == o.size_ && next_ == o.next_ && states_ == o.states_ &&
         next_states_ == o.next_states_ && actions_ == o.actions_ && rewards_ == o.rewards_ &&
         num_object_rows_ == o.num_object_rows_ && num_argument_rows_ == o.num_argument_rows_;
}

}  // namespace stap::nn
