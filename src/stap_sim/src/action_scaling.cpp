#include "stap_sim/action_scaling.hpp"

#include <cmath>

namespace stap::sim {

const ActionRange& action_range(Skill skill) {
  // Reference §3 (table/primitive_actions.py).
  static const ActionRange kPick{{-0.2, -0.1, -0.05, -M_PI / 4}, {0.2, 0.1, 0.05, 3 * M_PI / 4}};
  static const ActionRange kPlace{{-1.0, -1.0, 0.0, -M_PI / 4}, {1.0, 1.0, 0.1, 3 * M_PI / 4}};
  static const ActionRange kPull{{-0.2, -0.4, -0.05, -M_PI / 2}, {0.0, -0.1, 0.05, M_PI / 2}};
  static const ActionRange kPush{{-0.4, 0.1, -0.05, -M_PI / 2}, {-0.2, 0.4, 0.05, M_PI / 2}};
  switch (skill) {
    case Skill::kPick: return kPick;
    case Skill::kPlace: return kPlace;
    case Skill::kPull: return kPull;
    case Skill::kPush: return kPush;
  }
  return kPick;
}

std::array<double, 4> scale_action(Skill skill, const Action& a) {
  const ActionRange& r = action_range(skill);
  std::array<double, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = r.low[i] + 0.5 * (a[i] + 1.0) * (r.high[i] - r.low[i]);
  return out;
}

Action normalize_action(Skill skill, const std::array<double, 4>& scaled) {
  const ActionRange& r = action_range(skill);
  Action out;
  for (int i = 0; i < 4; ++i) out[i] = 2.0 * (scaled[i] - r.low[i]) / (r.high[i] - r.low[i]) - 1.0;
  return out;
}

bool is_valid_action(const Action& action) {
  for (double v : action) {
    if (!std::isfinite(v) || v < -1.0 || v > 1.0) return false;
  }
  return true;
}

}  // namespace stap::sim
