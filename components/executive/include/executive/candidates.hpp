#pragma once

/// @file
/// The executive's choice among candidate skeletons is stap_planning's (stap_planning/candidates.hpp), the same
/// rule `stap_eval tamp` uses.

#include "stap_planning/candidates.hpp"

namespace executive {

using stap::planning::breaks_ties_by_uncertainty;
using stap::planning::CandidateScore;
using stap::planning::choose_candidate;
using stap::planning::plan_uncertainty;
using stap::planning::plans_every_candidate;
using stap::planning::ReusedFirstPlan;

}  // namespace executive
