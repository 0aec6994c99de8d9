// `stap_eval merge DIR... --out OUT`: the canonical result of evaluation shards (stap_eval_shards.hpp), the same
// files `stap_eval run` writes for the same work: OUT/episodes.csv sorted by (task, method, instance), the summary
// and the charts.

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "stap_cli/cli.hpp"
#include "stap_eval_commands.hpp"
#include "stap_eval_report.hpp"
#include "stap_eval_shards.hpp"
#include "stap_nn/file_io.hpp"

namespace stap::apps {

namespace fs = std::filesystem;

namespace {

constexpr const char* kAbout = R"(Checks every shard (marker, checksum, its rows exactly its work) and that no episode is in two shards
and all have one preset; by default also that the shards form a full grid (every task with every method, no
instance missing between the first and the last): a missing, incomplete or corrupt shard is named. Then
writes OUT/episodes.csv (rows sorted by task, method, instance), OUT/skipped.csv (episodes whose scene could
not be generated, if any) and the report of `stap_eval report OUT`. Exit status 1 names every bad shard.)";

std::string key_text(const EpisodeKey& k) {
  return std::get<0>(k) + "/" + std::get<1>(k) + "/" + std::to_string(std::get<2>(k));
}

// "2-3, 7" for the instances in [first, last] that are not in `have`.
std::string missing_ranges(const std::set<int>& have, int first, int last) {
  std::string out;
  for (int i = first; i <= last; ++i) {
    if (have.count(i)) continue;
    int j = i;
    while (j + 1 <= last && !have.count(j + 1)) ++j;
    out += (out.empty() ? "" : ", ") + std::to_string(i) + (j > i ? "-" + std::to_string(j) : "");
    i = j;
  }
  return out;
}

struct MergeOptions {
  std::vector<std::string> shards;
  std::string out;
  std::string command;
  bool allow_gaps = false;
};

}  // namespace

MergeResult merge_shards(const std::vector<std::string>& directories, const std::string& out,
                         const std::string& command, bool require_complete_grid) {
  std::vector<std::string> problems;
  std::vector<Shard> shards;
  for (const std::string& d : directories) {
    try {
      shards.push_back(read_shard(d));
    } catch (const ShardError& e) {
      problems.push_back(e.what());
    }
  }
  std::map<EpisodeKey, std::string> owner;  // episode → the shard that holds it
  std::map<std::pair<std::string, std::string>, std::set<int>> grid;
  std::set<std::string> tasks, methods, presets;
  for (const Shard& s : shards) {
    presets.insert(s.work.preset);
    for (const EpisodeKey& k : work_keys(s.work)) {
      const auto [it, fresh] = owner.emplace(k, s.directory);
      if (!fresh) {
        problems.push_back("episode " + key_text(k) + " is in two shards: " + it->second + " and " + s.directory);
        break;  // one line per pair of overlapping shards is enough
      }
      grid[{std::get<0>(k), std::get<1>(k)}].insert(std::get<2>(k));
      tasks.insert(std::get<0>(k));
      methods.insert(std::get<1>(k));
    }
  }
  if (presets.size() > 1) {
    std::string names;
    for (const auto& p : presets) names += (names.empty() ? "" : ", ") + p;
    problems.push_back("the shards are of different planner presets: " + names);
  }
  if (require_complete_grid && !grid.empty()) {
    int first = grid.begin()->second.empty() ? 0 : *grid.begin()->second.begin(), last = first;
    for (const auto& [pair, instances] : grid) {
      first = std::min(first, *instances.begin());
      last = std::max(last, *instances.rbegin());
    }
    for (const std::string& t : tasks) {
      for (const std::string& m : methods) {
        const auto g = grid.find({t, m});
        const std::string gaps = missing_ranges(g == grid.end() ? std::set<int>{} : g->second, first, last);
        if (!gaps.empty()) {
          problems.push_back("no shard holds " + t + "/" + m + " instances " + gaps + " (a shard is missing)");
        }
      }
    }
  }
  if (directories.empty()) problems.push_back("no shard directories given");
  if (!problems.empty()) {
    std::string text = std::to_string(problems.size()) + " problem(s) with the shards:";
    for (const std::string& p : problems) text += "\n  " + p;
    throw ShardError(text);
  }

  fs::create_directories(out);
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("episodes", 0) == 0 && entry.path().extension() == ".csv" && name != kShardEpisodes) {
      throw ShardError(out + " holds " + name + " (rows of another layout), which its report would count too: "
                       "merge into a new directory");
    }
  }
  MergeResult result;
  std::vector<EpisodeRecord> records;
  std::string skipped = "task,method,instance,reason\n";
  for (Shard& s : shards) {
    records.insert(records.end(), s.records.begin(), s.records.end());
    for (const SkippedEpisode& e : s.skipped) {
      std::string reason = e.reason;
      std::replace(reason.begin(), reason.end(), ',', ';');
      std::replace(reason.begin(), reason.end(), '\n', ' ');
      skipped += e.task + "," + e.method + "," + std::to_string(e.instance) + "," + reason + "\n";
      ++result.skipped;
    }
  }
  sort_episodes(records);
  std::string text = episode_csv_header() + "\n";
  for (const EpisodeRecord& r : records) text += to_csv_row(r) + "\n";
  nn::write_file_atomically((fs::path(out) / kShardEpisodes).string(), text);
  if (result.skipped > 0) {
    nn::write_file_atomically((fs::path(out) / "skipped.csv").string(), skipped);
  } else {
    fs::remove(fs::path(out) / "skipped.csv");
  }
  nn::write_file_atomically((fs::path(out) / "command.txt").string(), command + "\n");
  write_evaluation_report(out, command);
  result.shards = static_cast<int>(shards.size());
  result.rows = static_cast<long>(records.size());
  return result;
}

void add_eval_merge_command(cli::Command& program) {
  auto o = std::make_shared<MergeOptions>();
  cli::Command& c = program.subcommand("merge", "merge evaluation shards into one result (rows, summary, charts)");
  c.option("DIR", o->shards, "shard directories (written by stap_eval shard)").required();
  c.out(o->out, "the merged evaluation directory (created)").required();
  c.option("--command", o->command, "the command summary.md names (empty: this command line)").value_name("TEXT");
  c.flag("--allow-gaps", o->allow_gaps, "accept shards that do not form a full grid of tasks, methods, instances");
  c.footer(kAbout);
  c.action([o, command = &c] {
    const MergeResult r = merge_shards(o->shards, o->out, o->command.empty() ? command->command_line() : o->command,
                                       !o->allow_gaps);
    std::cout << "merged " << r.shards << " shards: " << r.rows << " episode rows"
              << (r.skipped ? ", " + std::to_string(r.skipped) + " skipped (skipped.csv)" : std::string()) << " in "
              << o->out << "\n";
    return cli::kExitSuccess;
  });
}

}  // namespace stap::apps
