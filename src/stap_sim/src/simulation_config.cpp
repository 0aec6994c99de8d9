#include "stap_sim/simulation_config.hpp"

#include <cmath>

#include "stap_core/errors.hpp"

namespace stap::sim {

SimulationConfig SimulationConfig::paper_era() {
  SimulationConfig c;
  c.time_step = 1.0 / 240.0;
  c.box_sizes = kBoxSizesPaper;
  c.pull_push_allow_collisions = true;
  c.aabb_epsilon = 0.01;
  c.workspace_precheck = false;
  return c;
}

namespace {

// Checks each field against the Range declared in serialize(), so there is one list of limits.
class Validator {
 public:
  template <class T>
  void field(const char* name, T& value, std::string = {}) {
    check_finite(name, value);
  }
  template <class T>
  void field(const char* name, T& value, std::string, stap::config::Range range) {
    check_finite(name, value);
    if constexpr (std::is_arithmetic_v<T>) {
      const double v = static_cast<double>(value);
      if ((range.min && v < *range.min) || (range.max && v > *range.max)) {
        throw InvalidArgumentError(std::string("SimulationConfig.") + name + " = " + std::to_string(v) +
                                   " is outside " + range.to_string());
      }
    }
  }
  template <class T>
  void field(const char* name, T& value, std::string, stap::config::Choices choices) {
    for (const std::string& c : choices.values) {
      if (value == c) return;
    }
    throw InvalidArgumentError(std::string("SimulationConfig.") + name + " = '" + value + "' is not one of " +
                               choices.to_string());
  }

 private:
  template <class T>
  static void check_finite(const char* name, const T& value) {
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) throw InvalidArgumentError(std::string("SimulationConfig.") + name + " is not finite");
    }
  }
};

}  // namespace

void SimulationConfig::validate() const {
  SimulationConfig copy = *this;
  Validator v;
  copy.serialize(v);
  for (int link : collision_links) {
    if (link < 1 || link > 7) {
      throw InvalidArgumentError("SimulationConfig.collision_links: link " + std::to_string(link) +
                                 " is not in 1..7 (the hand always collides)");
    }
  }
}

}  // namespace stap::sim
