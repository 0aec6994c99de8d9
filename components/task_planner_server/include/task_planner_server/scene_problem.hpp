#pragma once

/// @file
/// A scene as a PDDL problem, so that a goal can be given over any scene: the scene's objects typed by
/// their kind and the initial state read from the scene by the geometric predicate evaluator
/// (stap::sim::holds(), predicates.hpp).
///
/// Types: a box is `box`, a hook `tool`, a rack `rack` when the domain declares that type and `unmovable`
/// otherwise; the table is the domain's constant `table` (or an `unmovable` object when the domain has no
/// such constant); an object whose kind the domain has no type for takes no part. Atoms: for every predicate of the domain, every type-correct tuple of distinct objects
/// that the evaluator accepts for that predicate (kinds, e.g. infront's second argument a rack) and finds
/// true; tuples the evaluator rejects are false. A predicate the evaluator does not know is an error: the
/// scene cannot say whether it holds.

#include <string>
#include <vector>

#include "stap_core/snapshot.hpp"
#include "stap_symbolic/pddl.hpp"

namespace task_planner_server {

struct SceneProblem {
  std::string text;                ///< the PDDL problem: (define (problem NAME) (:domain ...) ...)
  std::vector<std::string> atoms;  ///< its initial state, "(on hook table)", in predicate then object order
};

/// @throws stap::InvalidArgumentError for a domain predicate without a geometric evaluator, or a domain
///         constant the scene lacks.
SceneProblem scene_problem(const stap::symbolic::Domain& domain, const stap::WorldSnapshot& scene,
                           const std::string& goal, const std::string& name = "scene");

}  // namespace task_planner_server
