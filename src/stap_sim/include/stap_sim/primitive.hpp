#pragma once

/// @file
/// The calls and results of the four manipulation primitives (reference §3), and why they fail.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stap_core/snapshot.hpp"

namespace stap::sim {

/// The primitives of the table domain.
enum class Skill { kPick, kPlace, kPull, kPush };

/// Lower-case name: "pick", "place", "pull", "push".
const char* to_string(Skill skill);
/// Parses a lower-case skill name (case-insensitive); std::nullopt when unknown.
std::optional<Skill> parse_skill(std::string_view name);

/// Argument counts: Pick(obj, support) 2, Place(obj, target) 2, Pull(target, hook) 2,
/// Push(target, hook[, rack]) 2 or 3.
int min_arguments(Skill skill);
int max_arguments(Skill skill);

/// A normalised action: every component in [−1, 1]; the primitive alone scales it (DESIGN §3).
using Action = std::array<double, 4>;

/// One primitive invocation, e.g. {"pick", {"red_box", "table"}, {0, 0, 0, -0.5}}.
struct PrimitiveCall {
  std::string skill;
  std::vector<std::string> arguments;
  Action action{};
};

/// Why a primitive failed. Every value but kNone gives reward 0.
enum class FailureReason {
  kNone = 0,
  kNotHolding,          ///< Place/Pull/Push without the required object in hand
  kAlreadyHolding,      ///< Pick with something in hand
  kOutOfWorkspace,      ///< pre-check: object or pre-pose outside x ≥ 0.40, r < 0.70
  kBehindBase,          ///< Pull target with x < 0
  kIkFailure,           ///< a commanded pose or path has no IK solution within tolerance
  kNoCollisionFreePath, ///< the free-space move to a pre-pose collides
  kCollision,           ///< hand or held object touched a non-argument object during an approach
  kObjectMoved,         ///< a non-argument object moved ≥ 5 cm or ≥ 5°
  kJammed,              ///< a contact force or depth exceeded the jam limit
  kGraspFailed,         ///< fingers closed fully, or pads not both on the object with inward normals
  kDroppedTooHigh,      ///< Place released the object more than 5 cm above the target
  kFellBelowTable,      ///< an argument object ended below the table top
  kNotUpright,          ///< the target/placed object is not upright
  kNotOnTarget,         ///< Place: object not resting on the target
  kNotInWorkspace,      ///< Pull: target not in the workspace afterwards
  kInsufficientMotion,  ///< Pull not ≥ 1 cm closer / Push not ≥ 1 cm farther
  kNotUnderRack,        ///< Push: target not under the rack
  kPhysicsError,        ///< NaN or blow-up in the simulation
};

/// Identifier-like name, e.g. "out_of_workspace".
const char* to_string(FailureReason reason);

/// What a primitive execution returns.
struct PrimitiveResult {
  /// 1 on success, 0 otherwise (single-step episode, reference §1.4).
  double reward = 0.0;
  FailureReason failure = FailureReason::kNone;
  /// Human-readable reason naming the object(s), empty on success.
  std::string message;
  /// Whether the reference would truncate (an exception-style abort rather than a judged outcome).
  bool truncated = false;
  /// The world after the primitive (settled).
  WorldSnapshot state;
  /// Simulated time [s], physics steps and wall-clock time [s] spent.
  double simulated_time = 0.0;
  long steps = 0;
  double wall_time = 0.0;

  bool success() const { return failure == FailureReason::kNone; }
};

}  // namespace stap::sim
