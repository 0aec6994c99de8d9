#pragma once

// Shared by `stap_eval run` and `stap_eval report`.

#include <string>
#include <vector>

#include "evaluation.hpp"

namespace stap::apps {

/// Every episode row of DIR/episodes*.csv, ordered by instance.
std::vector<EpisodeRecord> read_evaluation_directory(const std::string& directory);
/// Writes summary.csv, summary.md (naming `command`), task_success.png and subgoal_completion.png into DIR.
void write_evaluation_report(const std::string& directory, const std::string& command);

}  // namespace stap::apps
