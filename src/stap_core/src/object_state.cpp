#include "stap_core/object_state.hpp"

#include "stap_core/errors.hpp"

namespace stap {

const char* to_string(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kTable:
      return "table";
    case ObjectKind::kBox:
      return "box";
    case ObjectKind::kHook:
      return "hook";
    case ObjectKind::kRack:
      return "rack";
  }
  return "unknown";
}

std::optional<ObjectKind> parse_object_kind(std::string_view name) {
  for (ObjectKind kind : {ObjectKind::kTable, ObjectKind::kBox, ObjectKind::kHook, ObjectKind::kRack}) {
    if (name == to_string(kind)) return kind;
  }
  return std::nullopt;
}

ObjectKind object_kind_from_string(std::string_view name) {
  if (auto kind = parse_object_kind(name)) return *kind;
  throw InvalidArgumentError("unknown object kind '" + std::string(name) +
                              "' (expected one of: table, box, hook, rack)");
}

std::array<double, kObjectFeatures> ObjectState::to_features() const {
  std::array<double, kObjectFeatures> features{};
  const Eigen::Vector3d rotation_vector = axis_angle_from_quaternion(pose.orientation);
  for (int i = 0; i < 3; ++i) {
    features[feature::kPositionX + i] = pose.position[i];
    features[feature::kAxisAngleX + i] = rotation_vector[i];
    features[feature::kBoxSizeX + i] = box_size[i];
  }
  features[feature::kHeadLength] = head_length;
  features[feature::kHandleLength] = handle_length;
  features[feature::kHandleY] = handle_y;
  return features;
}

ObjectState ObjectState::from_features(const double* features) {
  ObjectState state;
  Eigen::Vector3d rotation_vector;
  for (int i = 0; i < 3; ++i) {
    state.pose.position[i] = features[feature::kPositionX + i];
    rotation_vector[i] = features[feature::kAxisAngleX + i];
    state.box_size[i] = features[feature::kBoxSizeX + i];
  }
  state.pose.orientation = quaternion_from_axis_angle(rotation_vector);
  state.head_length = features[feature::kHeadLength];
  state.handle_length = features[feature::kHandleLength];
  state.handle_y = features[feature::kHandleY];
  return state;
}

ObjectState ObjectState::box_shaped(const Pose& pose, const Eigen::Vector3d& size) {
  ObjectState state;
  state.pose = pose;
  state.box_size = size;
  return state;
}

ObjectState ObjectState::hook_shaped(const Pose& pose, double head_length, double handle_length, double handle_y) {
  ObjectState state;
  state.pose = pose;
  state.head_length = head_length;
  state.handle_length = handle_length;
  state.handle_y = handle_y;
  return state;
}

bool operator==(const ObjectState& a, const ObjectState& b) {
  return a.pose.position == b.pose.position && a.pose.orientation.coeffs() == b.pose.orientation.coeffs() &&
         a.box_size == b.box_size && a.head_length == b.head_length && a.handle_length == b.handle_length &&
         a.handle_y == b.handle_y;
}

bool operator!=(const ObjectState& a, const ObjectState& b) { return !(a == b); }

bool operator==(const SceneObject& a, const SceneObject& b) {
  return a.name == b.name && a.kind == b.kind && a.state == b.state;
}

bool operator!=(const SceneObject& a, const SceneObject& b) { return !(a == b); }

bool approx_equal(const ObjectState& a, const ObjectState& b, double position_tolerance, double angle_tolerance) {
  auto close = [position_tolerance](double x, double y) { return std::abs(x - y) <= position_tolerance; };
  return approx_equal(a.pose, b.pose, position_tolerance, angle_tolerance) &&
         (a.box_size - b.box_size).cwiseAbs().maxCoeff() <= position_tolerance && close(a.head_length, b.head_length) &&
         close(a.handle_length, b.handle_length) && close(a.handle_y, b.handle_y);
}

}  // namespace stap
