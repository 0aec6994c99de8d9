// `stap_eval report DIR`: reads DIR/episodes*.csv and writes DIR/summary.csv, DIR/summary.md,
// DIR/task_success.png and DIR/subgoal_completion.png.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "evaluation.hpp"
#include "stap_eval_commands.hpp"
#include "stap_eval_report.hpp"

namespace stap::apps {

namespace {

constexpr const char* kUsage = R"(usage: stap_eval report DIR [--command TEXT]

Summarises the episodes in DIR/episodes*.csv per task and method: task success with its 95 % interval,
sub-goal completion, predicted success, planning time of the first plan (median, p90), failures by step and
reason. Writes DIR/summary.csv, DIR/summary.md, DIR/task_success.png and DIR/subgoal_completion.png.

options:
  --command TEXT   the command named in summary.md as the one that produced it (default: the recorded one)
)";

}  // namespace

std::vector<EpisodeRecord> read_evaluation_directory(const std::string& directory) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("episodes", 0) == 0 && entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<EpisodeRecord> records;
  for (const auto& f : files) {
    std::vector<EpisodeRecord> more = read_episode_csv(f.string());
    records.insert(records.end(), more.begin(), more.end());
  }
  // Order by instance so that the summary does not depend on which worker ran what.
  std::stable_sort(records.begin(), records.end(),
                   [](const EpisodeRecord& a, const EpisodeRecord& b) { return a.instance < b.instance; });
  return records;
}

void write_evaluation_report(const std::string& directory, const std::string& command) {
  const std::vector<SummaryRow> rows = summarize(read_evaluation_directory(directory));
  const std::filesystem::path dir(directory);
  write_summary_csv((dir / "summary.csv").string(), rows);
  write_summary_markdown((dir / "summary.md").string(), rows, command);
  write_summary_charts(directory, rows);
  std::cout << "report: " << (dir / "summary.md").string() << ", summary.csv, task_success.png, subgoal_completion.png ("
            << rows.size() << " task-method rows)\n";
}

int eval_report_command(const std::vector<std::string>& args) {
  return run_guarded("stap_eval report", kUsage, args, [&] {
    std::string directory, command;
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (args[i] == "--command") command = option_value(args, i);
      else if (!args[i].empty() && args[i][0] == '-') throw UsageError("unknown option '" + args[i] + "'");
      else if (directory.empty()) directory = args[i];
      else throw UsageError("one directory, please");
    }
    if (directory.empty()) throw UsageError("DIR is required");
    if (!std::filesystem::is_directory(directory)) throw UsageError("'" + directory + "' is not a directory");
    if (command.empty()) {
      std::ifstream recorded(std::filesystem::path(directory) / "command.txt");
      std::getline(recorded, command);
      if (command.empty()) command = "stap_eval report " + directory;
    }
    write_evaluation_report(directory, command);
    return 0;
  });
}

}  // namespace stap::apps
