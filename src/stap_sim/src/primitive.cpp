#include "stap_sim/primitive.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace stap::sim {

const char* to_string(Skill skill) {
  switch (skill) {
    case Skill::kPick: return "pick";
    case Skill::kPlace: return "place";
    case Skill::kPull: return "pull";
    case Skill::kPush: return "push";
  }
  return "unknown";
}

std::optional<Skill> parse_skill(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (Skill s : {Skill::kPick, Skill::kPlace, Skill::kPull, Skill::kPush}) {
    if (lower == to_string(s)) return s;
  }
  return std::nullopt;
}

int min_arguments(Skill) { return 2; }
int max_arguments(Skill skill) { return skill == Skill::kPush ? 3 : 2; }

const char* to_string(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNone: return "none";
    case FailureReason::kNotHolding: return "not_holding";
    case FailureReason::kAlreadyHolding: return "already_holding";
    case FailureReason::kOutOfWorkspace: return "out_of_workspace";
    case FailureReason::kBehindBase: return "behind_base";
    case FailureReason::kIkFailure: return "ik_failure";
    case FailureReason::kNoCollisionFreePath: return "no_collision_free_path";
    case FailureReason::kCollision: return "collision";
    case FailureReason::kObjectMoved: return "object_moved";
    case FailureReason::kJammed: return "jammed";
    case FailureReason::kGraspFailed: return "grasp_failed";
    case FailureReason::kDroppedTooHigh: return "dropped_too_high";
    case FailureReason::kFellBelowTable: return "fell_below_table";
    case FailureReason::kNotUpright: return "not_upright";
    case FailureReason::kNotOnTarget: return "not_on_target";
    case FailureReason::kNotInWorkspace: return "not_in_workspace";
    case FailureReason::kInsufficientMotion: return "insufficient_motion";
    case FailureReason::kNotUnderRack: return "not_under_rack";
    case FailureReason::kPhysicsError: return "physics_error";
  }
  return "unknown";
}

}  // namespace stap::sim
