#pragma once

/// @file
/// The action sampler of the dataset pipeline (stap_reference.md §10.1): the reference's training sampler
/// (stap_sim/heuristics.hpp: heuristic + N(0, σ) with probability p, uniform otherwise), except that for Place
/// the heuristic's position and angle are drawn uniformly over the target's whole top (its height still computed so
/// that the held object's bottom meets the surface), so the datasets cover where on a target things go.

#include <random>
#include <string>
#include <vector>

#include "stap_core/snapshot.hpp"
#include "stap_sim/primitive.hpp"

namespace stap::data {

/// The sampler's version, recorded in every shard's manifest (generator.action_sampler) so that shards drawn by
/// another sampler are never mixed into a dataset. 1: Place positions scaled by the top's half extents in
/// metres, which crowded them into the middle centimetres of the rack; 2: Place positions over the whole top.
inline constexpr int kDatasetActionSamplerVersion = 2;

struct DatasetActionOptions {
  double heuristic_probability = 0.9;
  double noise_stddev = 0.05;
};

/// A normalised action in [−1, 1]⁴ for `skill` on `arguments` in `state`, drawn from `rng`.
/// @throws stap::NotFoundError for an argument not in the state.
sim::Action dataset_action(sim::Skill skill, const WorldSnapshot& state, const std::vector<std::string>& arguments,
                           std::mt19937_64& rng, const DatasetActionOptions& options = {});

}  // namespace stap::data
