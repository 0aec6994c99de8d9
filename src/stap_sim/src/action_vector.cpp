#include "stap_sim/action_vector.hpp"

#include <cmath>

#include "stap_core/errors.hpp"

namespace stap::sim {

Action checked_action(const ActionVector& action, const std::string& context) {
  Action out{};
  for (int i = 0; i < kActionDimension; ++i) {
    const float v = action[i];
    if (!(std::abs(v) <= 1.0f)) {  // also rejects NaN
      throw InvalidArgumentError((context.empty() ? std::string() : context + ": ") + "action[" +
                                 std::to_string(i) + "] = " + std::to_string(v) + " is not in [-1, 1]");
    }
    out[static_cast<std::size_t>(i)] = v;
  }
  return out;
}

ActionVector to_action_vector(const Action& action) {
  ActionVector out;
  for (int i = 0; i < kActionDimension; ++i) out[i] = static_cast<float>(action[static_cast<std::size_t>(i)]);
  return out;
}

std::string failure_text(const PrimitiveResult& result) {
  if (result.success()) return {};
  return std::string(to_string(result.failure)) + (result.message.empty() ? std::string() : ": " + result.message);
}

}  // namespace stap::sim
