#pragma once

// Evaluation shards: the unit of batch work of `stap_eval shard`, `stap_eval merge` and `stap_eval run`.
//
// A shard is a directory holding
//   episodes.csv  the rows of tasks × methods × instances [first, first + count), sorted by (task, method, instance);
//   shard.json    the completion marker: the work, the row count, episodes.csv's size and FNV-1a checksum, and the
//                 episodes whose scene could not be generated (they have no row, but they are done).
// It is staged in a hidden sibling directory and renamed into place, so a shard directory is either absent or
// complete: two runs of the same shard at once both stage theirs, the first rename wins and the second is
// discarded (its rows are the same apart from the timing columns: every episode is seeded by its instance).

#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "evaluation.hpp"

namespace stap::apps {

/// A shard that is missing, incomplete, corrupt or does not fit the others. The message names its directory.
class ShardError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The work of one shard: every (task, method, instance) of the product.
struct ShardWork {
  std::vector<std::string> tasks;    ///< task names (as the rows record them)
  std::vector<std::string> methods;
  int first_instance = 0;
  int instances = 0;
  std::string preset;                ///< the planner preset's name
};

/// An episode whose scene could not be generated from any of its seeds: done, without a row.
struct SkippedEpisode {
  std::string task;
  std::string method;
  int instance = 0;
  std::string reason;
};

/// A verified shard.
struct Shard {
  std::string directory;
  ShardWork work;
  std::vector<EpisodeRecord> records;
  std::vector<SkippedEpisode> skipped;
};

using EpisodeKey = std::tuple<std::string, std::string, int>;

inline constexpr const char* kShardMarker = "shard.json";
inline constexpr const char* kShardEpisodes = "episodes.csv";

/// Orders rows by (task, method, instance): the canonical order of shards and merged results.
void sort_episodes(std::vector<EpisodeRecord>& records);

/// Reads and checks the shard in `directory`: the marker is there and readable, episodes.csv has the recorded
/// size and checksum, and its rows plus the skipped episodes are exactly the work, once each.
/// @throws ShardError naming the directory and what is wrong.
Shard read_shard(const std::string& directory);

/// Installs a finished shard as `directory` (staged beside it, renamed into place). Returns false, leaving the
/// existing one, when `directory` already holds a complete shard of the same work (another run of it finished
/// first); a directory that is not a readable shard is moved aside to `<directory>.corrupt.<pid>` first.
/// @throws ShardError when `directory` holds a shard of different work; nn::FileFormatError on a write error.
bool install_shard(const std::string& directory, const ShardWork& work, std::vector<EpisodeRecord> records,
                   const std::vector<SkippedEpisode>& skipped, const std::string& command);

bool same_work(const ShardWork& a, const ShardWork& b);

/// Every (task, method, instance) a shard of `work` covers.
std::set<EpisodeKey> work_keys(const ShardWork& work);

}  // namespace stap::apps

namespace stap::apps {

/// What merge_shards wrote.
struct MergeResult {
  int shards = 0;
  long rows = 0;
  long skipped = 0;
};

/// Reads every shard of `directories` and writes the canonical result into `out`: episodes.csv (every row, sorted
/// by (task, method, instance)), skipped.csv when episodes were skipped, then the report (summary.csv, summary.md
/// naming `command`, the charts). Refuses, naming every bad shard at once: a missing, incomplete or corrupt shard,
/// an episode in two shards, shards of different presets, and (with `require_complete_grid`) a (task, method)
/// whose instances have a gap or a task without a method the others have.
/// @throws ShardError listing the problems; nothing is written into `out` then.
MergeResult merge_shards(const std::vector<std::string>& directories, const std::string& out,
                         const std::string& command, bool require_complete_grid);

}  // namespace stap::apps
