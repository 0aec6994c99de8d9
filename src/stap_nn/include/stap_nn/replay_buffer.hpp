#pragma once

/// @file
/// The replay buffer of single-step skill training. It keeps what the dynamics models and SCOD need later,
/// and saves to disk as a safetensors file (tensors replay.state [N, 96], replay.next_state [N, 96],
/// replay.action [N, 4], replay.reward [N], replay.num_object_rows and replay.num_argument_rows U8 [N];
/// metadata: format "stap.replay_buffer", version, capacity, ring position, and the caller's JSON
/// description such as the skill and state layout) so that Python tools can read it too.
///
/// States are stored in dynamics order (never shuffled). A batch for SAC re-derives the policy state from
/// it: the other objects (rows num_argument_rows + 1 .. num_object_rows) are shuffled afresh every time a
/// transition is sampled, as the reference's encoder does on every encode, using stap::policy_row_order.

#include <cstdint>
#include <string>
#include <vector>

#include "stap_core/environment.hpp"
#include "stap_nn/json_values.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/safetensors.hpp"

namespace stap::nn {

struct Transition {
  StateVector state = StateVector::Zero();       ///< dynamics order
  ActionVector action = ActionVector::Zero();
  float reward = 0.0f;
  StateVector next_state = StateVector::Zero();  ///< dynamics order
  int num_object_rows = 0;
  int num_argument_rows = 0;
};
bool operator==(const Transition& a, const Transition& b);

/// One SAC update's data: policy states B × 96, actions B × 4, rewards B × 1.
struct SacBatch {
  MatrixF states;
  MatrixF actions;
  MatrixF rewards;
};

class ReplayBuffer {
 public:
  /// @throws stap::InvalidArgumentError for capacity 0.
  explicit ReplayBuffer(std::size_t capacity);

  std::size_t capacity() const { return capacity_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  /// Appends; when full, overwrites the oldest transition.
  /// @throws stap::InvalidArgumentError for row counts outside 0 ≤ arguments ≤ objects < kMaxObjects.
  void add(const Transition& t);
  /// Transition i in insertion order (0 = oldest still held). @throws std::out_of_range.
  Transition at(std::size_t i) const;

  /// Fills `out` with `batch` transitions drawn uniformly with replacement; the policy states have the other
  /// objects shuffled when `shuffle_other_objects` (else they equal the stored dynamics-order states).
  /// Reuses out's memory. @throws stap::FailedPreconditionError when empty.
  void sample(int batch, Rng& rng, bool shuffle_other_objects, SacBatch& out) const;

  /// Views for writing to a safetensors file (checkpoints embed a buffer through these); names start with
  /// `prefix` ("replay.").
  std::vector<TensorView> tensor_views(const std::string& prefix = "replay.") const;
  /// Metadata entries describing the ring (capacity, position) under `prefix`.
  std::map<std::string, std::string> metadata(const std::string& prefix = "replay.") const;
  /// Restores what tensor_views/metadata wrote. @throws FileFormatError on missing or inconsistent data.
  static ReplayBuffer from_file(const SafetensorsFile& file, const std::string& prefix = "replay.");

  /// Saves atomically; `description` (e.g. skill, state layout, normalisation) goes into the metadata as
  /// JSON under "description". @throws FileFormatError.
  void save(const std::string& path, const Json& description = Json::object()) const;
  /// @param description receives the saved description when non-null. @throws FileFormatError.
  static ReplayBuffer load(const std::string& path, Json* description = nullptr);

  bool operator==(const ReplayBuffer& other) const;

 private:
  std::size_t physical(std::size_t i) const;
  std::size_t capacity_;
  std::size_t size_ = 0;
  std::size_t next_ = 0;  // physical slot of the next add once full
  std::vector<float> states_, next_states_, actions_, rewards_;
  std::vector<std::uint8_t> num_object_rows_, num_argument_rows_;
};

}  // namespace stap::nn
