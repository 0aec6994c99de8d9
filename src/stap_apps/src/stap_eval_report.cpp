// `stap_eval report DIR`: reads DIR/episodes*.csv and writes DIR/summary.csv, DIR/summary.md,
// DIR/task_success.png and DIR/subgoal_completion.png.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "evaluation.hpp"
#include "stap_cli/cli.hpp"
#include "stap_eval_commands.hpp"
#include "stap_eval_report.hpp"

namespace stap::apps {

namespace {

constexpr const char* kAbout = R"(Summarises the episodes in DIR/episodes*.csv per task and method: task success with its 95 % interval,
sub-goal completion, predicted success, planning time of the first plan (median, p90), failures by step and
reason. Writes DIR/summary.csv, DIR/summary.md, DIR/task_success.png and DIR/subgoal_completion.png.)";

struct ReportOptions {
  std::string directory;
  std::string command;
};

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

void add_eval_report_command(cli::Command& program) {
  auto o = std::make_shared<ReportOptions>();
  cli::Command& c =
      program.subcommand("report", "summarise the episodes of an evaluation directory (CSV, markdown, PNG)");
  c.option("DIR", o->directory, "the evaluation directory").required().existing_directory();
  c.option("--command", o->command,
           "the command summary.md names as the one that produced it (empty: the one recorded in DIR)")
      .value_name("TEXT");
  c.footer(kAbout);
  c.action([o] {
    std::string command = o->command;
    if (command.empty()) {
      std::ifstream recorded(std::filesystem::path(o->directory) / "command.txt");
      std::getline(recorded, command);
      if (command.empty()) command = "stap_eval report " + o->directory;
    }
    write_evaluation_report(o->directory, command);
    return cli::kExitSuccess;
  });
}

}  // namespace stap::apps
