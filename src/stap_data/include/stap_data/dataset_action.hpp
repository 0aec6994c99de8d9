#pragma once

/// @file
/// The action sampler of the dataset pipeline (stap_reference.md §10.1): the reference's training sampler
/// (stap_sim/heuristics.hpp: heuristic + N(0, σ) with probability p, uniform otherwise), except that for Place
/// the heuristic's position and angle are drawn uniformly over the part of the target's top that the arm can
/// reach (its height still computed so that the held object's bottom meets the surface), so the datasets cover
/// where on a target things go. The rack stands at its position limit, where most of its top lies beyond the
/// workspace: drawn over the whole top, 70 % of the heuristic's rack placements failed out_of_workspace, a
/// label the uniform 10 % teach as well, and left few samples where the boxes on the rack compete for room.

#include <random>
#include <string>
#include <vector>

#include "stap_core/snapshot.hpp"
#include "stap_nn/skill_library.hpp"
#include "stap_sim/primitive.hpp"

namespace stap::data {

/// The sampler's version for `skill`, recorded in every shard's manifest (generator.action_sampler) so that
/// shards drawn by another sampler are never mixed into a dataset; a manifest without it is version 1. Pick, Pull
/// and Push: 1. Place: 1 scaled its positions by the top's half extents in metres, which crowded them into the
/// middle centimetres of the rack; 2 drew them over the whole top; 3 over its reachable part.
int dataset_action_sampler_version(sim::Skill skill);

struct DatasetActionOptions {
  double heuristic_probability = 0.9;
  double noise_stddev = 0.05;
  /// The workspace Place's pre-pose must lie in (sim::SimulationConfig's workspace_x_min and workspace_radius).
  double workspace_x_min = 0.40;
  double workspace_radius = 0.70;
  /// Positions drawn for Place's heuristic before one inside the workspace is given up on (the last is kept).
  int reachable_place_attempts = 20;
};

/// A normalised action in [−1, 1]⁴ for `skill` on `arguments` in `state`, drawn from `rng`.
/// @throws stap::NotFoundError for an argument not in the state.
sim::Action dataset_action(sim::Skill skill, const WorldSnapshot& state, const std::vector<std::string>& arguments,
                           std::mt19937_64& rng, const DatasetActionOptions& options = {});

/// The action policy CEM starts its search around: the skill's deterministic action + N(0, sigma²) per
/// dimension, clamped to [−1, 1] (the held-out evaluation's planner-like actions, and the generator's
/// `action_library` actions).
sim::Action planner_like_action(const nn::LibrarySkill& skill, const StateVector& policy_state, double sigma,
                                std::mt19937_64& rng);

}  // namespace stap::data
