#pragma once

/// @file
/// The per-object state vector of reference §2: 12 numbers per object, 8 rows per world.

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "stap_core/geometry.hpp"

namespace stap {

/// Rows in an observation: the end effector plus up to seven objects (reference MAX_NUM_OBJECTS = 8).
constexpr int kMaxObjects = 8;
/// Features per row (reference §2).
constexpr int kObjectFeatures = 12;
/// Length of a flattened policy or dynamics state: kMaxObjects × kObjectFeatures.
constexpr int kStateDimension = kMaxObjects * kObjectFeatures;
static_assert(kStateDimension == 96, "the reference state vector is 96-D");

/// Feature layout of one row. Features [0, 6) are "dynamic" (pose), [6, 12) "static" (shape).
namespace feature {
constexpr int kPositionX = 0;
constexpr int kAxisAngleX = 3;
constexpr int kBoxSizeX = 6;
constexpr int kHeadLength = 9;
constexpr int kHandleLength = 10;
constexpr int kHandleY = 11;
constexpr int kFirstStatic = 6;
}  // namespace feature

/// The object categories of the table domain.
enum class ObjectKind { kTable, kBox, kHook, kRack };

/// Lower-case name: "table", "box", "hook", "rack".
const char* to_string(ObjectKind kind);

/// Parses a lower-case kind name; std::nullopt when unknown.
std::optional<ObjectKind> parse_object_kind(std::string_view name);

/// Parses a lower-case kind name.
/// @throws InvalidArgumentError (a std::invalid_argument) naming the bad value and the valid ones.
ObjectKind object_kind_from_string(std::string_view name);

/// One object's state: its pose and the shape parameters of reference §2. Boxes and the rack fill
/// `box_size` (full extents, metres); hooks fill head/handle lengths and handle_y and leave box_size zero;
/// the table and the end effector have zero shape features.
struct ObjectState {
  Pose pose;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();
  double head_length = 0.0;
  double handle_length = 0.0;
  double handle_y = 0.0;

  /// The 12 features: position (3), axis-angle (3, angle in [0, π]), box_size (3), head_length,
  /// handle_length, handle_y — exactly the reference order.
  std::array<double, kObjectFeatures> to_features() const;

  /// Inverse of to_features. Precondition: `features` points at kObjectFeatures readable doubles.
  /// The orientation comes back as the same rotation (round trip exact up to floating point).
  static ObjectState from_features(const double* features);

  /// A box-shaped state (boxes, the rack): pose and full extents.
  static ObjectState box_shaped(const Pose& pose, const Eigen::Vector3d& size);

  /// A hook state: pose, head length, handle length and handle_y (reference: 0.2, 0.38, −1.0).
  static ObjectState hook_shaped(const Pose& pose, double head_length, double handle_length, double handle_y);
};

/// A named object of the scene. `name` is unique within a scene (e.g. "table", "rack", "hook", "red_box").
struct SceneObject {
  std::string name;
  ObjectKind kind = ObjectKind::kBox;
  ObjectState state;
};

/// Exact equality of all fields (quaternions compared coefficient-wise).
bool operator==(const ObjectState& a, const ObjectState& b);
bool operator!=(const ObjectState& a, const ObjectState& b);
bool operator==(const SceneObject& a, const SceneObject& b);
bool operator!=(const SceneObject& a, const SceneObject& b);

/// Pose within the tolerances (see approx_equal(Pose, ...)), shape features within `position_tolerance`.
bool approx_equal(const ObjectState& a, const ObjectState& b, double position_tolerance = 1e-9,
                  double angle_tolerance = 1e-9);

}  // namespace stap
