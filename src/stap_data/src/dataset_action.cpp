#include "stap_data/dataset_action.hpp"

#include <algorithm>

#include "stap_core/errors.hpp"
#include "stap_sim/heuristics.hpp"
#include "stap_sim/scene.hpp"

namespace stap::data {
namespace {

/// Half extents of the top a Place puts things on, in the target's frame: the table's top, or the target's
/// own extents (rack, box).
Eigen::Vector2d top_half_extents(const SceneObject& target) {
  if (target.kind == ObjectKind::kTable) return {0.5 * sim::kTableLengthX, 0.5 * sim::kTableWidthY};
  const sim::LocalExtents e = sim::local_extents(target);
  return {0.5 * (e.max.x() - e.min.x()), 0.5 * (e.max.y() - e.min.y())};
}

}  // namespace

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
  const SceneObject* target = state.find_object(arguments.at(1));
  if (target == nullptr) throw NotFoundError("no object called '" + arguments.at(1) + "' in the scene");
  const Eigen::Vector2d half = top_half_extents(*target);
  // Place's x and y are metres in [−1, 1] (action_scaling.hpp): the normalised value is the offset itself.
  a[0] = half.x() * uniform(rng);
  a[1] = half.y() * uniform(rng);
  a[3] = uniform(rng);
  std::normal_distribution<double> noise(0.0, options.noise_stddev);
  for (double& v : a) v = std::clamp(v + noise(rng), -1.0, 1.0);
  return a;
}

}  // namespace stap::data
