#include "stap_core/observation.hpp"

#include <stdexcept>
#include <string>

#include "stap_core/errors.hpp"

namespace stap {

namespace {

void write_row(Observation* observation, int row, const ObjectState& state) {
  const auto features = state.to_features();
  for (int f = 0; f < kObjectFeatures; ++f) (*observation)(row, f) = features[f];
}

}  // namespace

Observation make_observation(const Pose& end_effector, const std::vector<SceneObject>& objects) {
  if (static_cast<int>(objects.size()) > kMaxObjects - 1) {
    throw InvalidArgumentError("an observation holds at most " + std::to_string(kMaxObjects - 1) +
                                " objects besides the end effector; got " + std::to_string(objects.size()));
  }
  Observation observation = Observation::Zero();
  ObjectState end_effector_state;
  end_effector_state.pose = end_effector;
  write_row(&observation, 0, end_effector_state);
  for (std::size_t i = 0; i < objects.size(); ++i) write_row(&observation, static_cast<int>(i) + 1, objects[i].state);
  return observation;
}

int count_object_rows(const Observation& observation) {
  for (int row = kMaxObjects - 1; row >= 1; --row) {
    if (!observation.row(row).isZero(0.0)) return row;
  }
  return 0;
}

ObjectState object_state_at(const Observation& observation, int row) {
  if (row < 0 || row >= kMaxObjects) throw std::out_of_range("observation row " + std::to_string(row));
  return ObjectState::from_features(observation.row(row).data());
}

}  // namespace stap
