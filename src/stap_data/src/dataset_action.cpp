#include "stap_data/dataset_action.hpp"

#include <algorithm>

#include "stap_sim/heuristics.hpp"
#include "stap_sim/place_position.hpp"

namespace stap::data {

int dataset_action_sampler_version(sim::Skill skill) { return skill == sim::Skill::kPlace ? 3 : 1; }

sim::Action dataset_action(sim::Skill skill, const WorldSnapshot& state, const std::vector<std::string>& arguments,
                           std::mt19937_64& rng, const DatasetActionOptions& options) {
  if (skill != sim::Skill::kPlace) {
    sim::HeuristicSamplerOptions o;
    o.heuristic_probability = options.heuristic_probability;
    o.noise_stddev = options.noise_stddev;
    return sim::sample_action(skill, state, arguments, rng, o);
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  if (!(unit(rng) < options.heuristic_probability)) return {uniform(rng), uniform(rng), uniform(rng), uniform(rng)};
  sim::Action a = sim::heuristic_action(skill, state, arguments, rng);  // the height that meets the surface
  // Place's normalised x and y span the target's whole top: the primitive maps [−1, 1] onto the target's
  // extents (the rack's 0.22 × 0.32 m top, the table's reachable band), so a uniform value is a uniform
  // position. Scaling by the top's half extents in metres instead would crowd 90 % of the dataset into the
  // middle centimetres of the rack, where a box already standing there makes every sample a collision.
  // Rejection keeps the positions whose pre-pose the workspace check admits (Place's x and y are not scaled:
  // normalised and physical values are equal).
  const SceneObject* target = state.find_object(arguments.at(1));
  const auto reachable = [&](double x, double y) {
    return sim::workspace_admits(sim::place_position_xy(*target, target->state.pose, x, y), options.workspace_x_min,
                                 options.workspace_radius);
  };
  for (int attempt = 0; attempt < std::max(1, options.reachable_place_attempts); ++attempt) {
    a[0] = uniform(rng);
    a[1] = uniform(rng);
    if (reachable(a[0], a[1])) break;
  }
  a[3] = uniform(rng);
  std::normal_distribution<double> noise(0.0, options.noise_stddev);
  for (double& v : a) v = std::clamp(v + noise(rng), -1.0, 1.0);
  return a;
}

sim::Action planner_like_action(const nn::LibrarySkill& skill, const StateVector& policy_state, double sigma,
                                std::mt19937_64& rng) {
  const ActionVector mean = nn::policy_action(skill, policy_state);
  std::normal_distribution<double> normal(0.0, 1.0);
  sim::Action a{};
  for (int i = 0; i < kActionDimension; ++i) {
    a[static_cast<std::size_t>(i)] = std::clamp(mean[i] + sigma * normal(rng), -1.0, 1.0);
  }
  return a;
}

}  // namespace stap::data
