#pragma once

/// @file
/// Training-time actions (reference §3 "Training-time random actions", Primitive.sample): a heuristic action
/// per primitive, and the sampler that uses it with probability 0.9 (plus N(0, 0.05) noise in normalised
/// space) and a uniform action otherwise.

#include <random>
#include <string>
#include <vector>

#include "stap_core/snapshot.hpp"
#include "stap_sim/primitive.hpp"

namespace stap::sim {

struct HeuristicSamplerOptions {
  double heuristic_probability = 0.9;
  double noise_stddev = 0.05;
};

/// The heuristic action for `skill` on `arguments` in `state`, normalised to [−1, 1]. Some heuristics are
/// random by design (Pick(hook): handle with probability 0.38/0.58 at a random point, else the head), so
/// this takes a generator; the others ignore it.
///   - Pick(box): offset 0, θ = 0. Pick(hook): see above (handle: θ = 0; head: θ = π/2).
///   - Place: the target's centre (for the table, the middle of the reference range: x 0.49, y 0), θ = 0,
///     z so the held object's bottom meets the surface.
///   - Pull: r_reach = −(0.5·hook_x − 2r − half-diagonal), θ = π/8, y = 0, r_pull so the target ends at
///     r ≈ 0.55 (mid-workspace), within the range.
///   - Push: r_reach = −0.5·hook_x − 2r − half-diagonal, θ = π/8, y = 0, r_push so the target reaches the
///     rack's centre (or 0.25 m without a rack), within the range.
/// (r_pull, r_push, y and Place's x, y are not specified by the reference heuristics; these choices are ours.)
/// @throws stap::NotFoundError for an unknown argument; InvalidArgumentError for a wrong arity.
Action heuristic_action(Skill skill, const WorldSnapshot& state, const std::vector<std::string>& arguments,
                        std::mt19937_64& rng);

/// The reference training sampler: with probability `heuristic_probability` the heuristic plus Gaussian noise
/// (clipped to [−1, 1]), otherwise uniform in [−1, 1]⁴.
Action sample_action(Skill skill, const WorldSnapshot& state, const std::vector<std::string>& arguments,
                     std::mt19937_64& rng, const HeuristicSamplerOptions& options = {});

}  // namespace stap::sim
