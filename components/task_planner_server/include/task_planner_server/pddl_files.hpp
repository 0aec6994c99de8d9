#pragma once

/// @file
/// The PDDL files of config/pddl/ by name: domains and problems (`<name>.pddl`) and TAMP problems
/// (`<name>.yaml`: a scene as config/tasks describes one, a PDDL domain and goal instead of a skeleton;
/// format in config/pddl/README.md).
///
/// The directory, first match wins: an explicit one, $STAP_PDDL_DIR, the installed
/// share/task_planner_server/pddl/, the source tree's config/pddl/ (stap::resolve_data_directory).

#include <filesystem>
#include <string>
#include <vector>

#include "stap_sim/task_spec.hpp"
#include "stap_symbolic/pddl.hpp"

namespace task_planner_server {

std::filesystem::path resolve_pddl_dir(const std::filesystem::path& explicit_dir = {});

/// The text of `<dir>/<name>.pddl`. @throws stap::NotFoundError naming the directory and the files there;
/// stap::InvalidArgumentError for a name that is not a plain identifier (no paths).
std::string read_pddl(const std::string& name, const std::filesystem::path& dir = {});

/// Stems of the *.pddl files of the directory, sorted.
std::vector<std::string> list_pddl(const std::filesystem::path& dir = {});

/// A TAMP problem: a scene distribution with a goal instead of a skeleton.
struct TampProblem {
  std::string name;
  std::string description;
  std::string domain;          ///< a domain of config/pddl
  std::string goal;            ///< PDDL, over the scene's objects
  int max_depth = 4;           ///< skeleton enumeration depth (the reference's evaluation: 4)
  std::string source;          ///< the file
  /// The scene as stap_sim reads a task (sim/reset's task_yaml): the file without the TAMP keys, with a
  /// placeholder skeleton that no one executes (stap_sim's tasks need one).
  std::string scene_yaml;
  stap::sim::TaskSpec scene;   ///< parsed scene_yaml (its skeleton cleared)
};

/// Parses a TAMP problem. Keys: name, description, domain, goal, max_depth, objects, initial_state (single
/// variant; the scene keys as in config/tasks). @throws stap::sim::TaskSpecError "<source>:<line>: ..." for
/// a bad file (a skeleton or variants, a missing goal or domain, a bad scene).
TampProblem parse_tamp_problem(const std::string& yaml_text, const std::string& source = "<string>");

/// `<dir>/<name>.yaml`. @throws stap::NotFoundError naming the directory and the TAMP problems there.
TampProblem load_tamp_problem(const std::string& name, const std::filesystem::path& dir = {});

/// Names of the TAMP problems (*.yaml) of the directory, sorted.
std::vector<std::string> list_tamp_problems(const std::filesystem::path& dir = {});

}  // namespace task_planner_server
