// `stap_data evaluate PRIMITIVE`: skill libraries measured on the same held-out episodes (held_out_evaluation.hpp)
// of the dataset distribution or of the SAC training distribution, over worker processes, resumable.
//
// Files in --out (stem <primitive>_<distribution>):
//   <stem>.episodes.csv — a row per episode, appended as episodes finish (one write per row, so rows of
//                         workers never mix; a row cut by a kill is dropped on resume), sorted at the end;
//   <stem>.json         — the settings, the libraries and the summary (success overall and on the feasible
//                         subset, calibration of the critics at deterministic and planner-like actions).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <unistd.h>

#include "process_pool.hpp"
#include "progress_bar.hpp"
#include "stap_core/errors.hpp"
#include "stap_data/dataset_action.hpp"
#include "stap_data/dataset_environment.hpp"
#include "stap_data/held_out_evaluation.hpp"
#include "stap_data_commands.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/json_config.hpp"
#include "stap_sim/skill_environment.hpp"

namespace stap::apps {
namespace {

namespace fs = std::filesystem;

struct NamedLibrary {
  std::string name, directory;
};

std::vector<NamedLibrary> parse_libraries(const std::vector<std::string>& specs) {
  std::vector<NamedLibrary> out;
  std::set<std::string> names;
  for (const std::string& spec : specs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) {
      throw cli::UsageError("--library: expected NAME=DIR, got '" + spec + "'");
    }
    NamedLibrary l{spec.substr(0, eq), spec.substr(eq + 1)};
    if (l.name.find_first_of(",.") != std::string::npos) {
      throw cli::UsageError("--library: the name '" + l.name + "' may not contain ',' or '.'");
    }
    if (!names.insert(l.name).second) throw cli::UsageError("--library: the name '" + l.name + "' is given twice");
    if (!fs::is_directory(l.directory)) throw cli::UsageError("--library " + spec + ": no directory " + l.directory);
    out.push_back(l);
  }
  if (out.empty()) throw cli::UsageError("--library NAME=DIR is required (one or more)");
  return out;
}

/// The environment of the chosen distribution and its search sampler (the dataset action sampler).
struct EvaluationEnvironment {
  std::unique_ptr<SkillEnvironment> environment;
  data::SearchSampler search;
};

/// The dataset action sampler on `environment`'s current scene (both environments expose scene() and
/// arguments()).
template <class Environment>
data::SearchSampler search_sampler(const Environment* environment, sim::Skill skill) {
  return [environment, skill](std::mt19937_64& rng) {
    const sim::Action a = data::dataset_action(skill, environment->scene().snapshot, environment->arguments(), rng);
    ActionVector v;
    for (int i = 0; i < kActionDimension; ++i) v[i] = static_cast<float>(a[static_cast<std::size_t>(i)]);
    return v;
  };
}

EvaluationEnvironment make_environment(const DataEvaluateOptions& o) {
  const sim::Skill skill = *sim::parse_skill(o.primitive);
  EvaluationEnvironment e;
  if (o.distribution == "dataset") {
    data::DatasetGeneratorConfig c;
    c.primitive = o.primitive;
    auto env = std::make_unique<data::DatasetSkillEnvironment>(c);
    e.search = search_sampler(env.get(), skill);
    e.environment = std::move(env);
  } else {
    sim::SkillEnvironmentConfig c;
    c.skill = o.primitive;
    auto env = std::make_unique<sim::SimulatedSkillEnvironment>(c);
    e.search = search_sampler(env.get(), skill);
    e.environment = std::move(env);
  }
  return e;
}

/// Complete rows of an episodes file, by episode index; a malformed row (cut by a kill) is dropped.
std::map<int, data::HeldOutEpisode> read_episodes(const std::string& path, const std::string& header,
                                                  std::size_t num_skills) {
  std::map<int, data::HeldOutEpisode> out;
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  if (!std::getline(in, line)) return out;
  if (line != header) {
    throw InvalidArgumentError(path + " was written for other libraries (header '" + line + "', expected '" +
                               header + "'): move it away or use another --out");
  }
  while (std::getline(in, line)) {
    try {
      data::HeldOutEpisode e = data::parse_held_out_csv_row(line, num_skills);
      out[e.index] = std::move(e);
    } catch (const InvalidArgumentError&) {
    }
  }
  return out;
}

void append_line(int fd, const std::string& line) {
  const std::string text = line + "\n";
  if (::write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
    throw std::runtime_error("cannot append to the episodes file");
  }
}

std::string percent(double v) {
  if (!std::isfinite(v)) return "  —  ";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

}  // namespace

int data_evaluate(const DataEvaluateOptions& o) {
  const std::vector<NamedLibrary> libraries = parse_libraries(o.libraries);
  data::HeldOutEvaluationConfig config;
  config.episodes = o.episodes;
  config.search_actions = o.search_actions;
  config.planner_noise = o.planner_noise;
  config.seed = o.seed;
  config.validate();

  nn::SkillLibraryOptions library_options;
  library_options.skills = {o.primitive};
  library_options.simulator_preset = "head";
  std::vector<std::unique_ptr<nn::SkillLibrary>> loaded;
  std::vector<data::SkillUnderTest> skills;
  std::vector<std::string> names;
  for (const NamedLibrary& l : libraries) {
    loaded.push_back(nn::SkillLibrary::load(l.directory, library_options));
    skills.push_back({l.name, &loaded.back()->skill(o.primitive)});
    names.push_back(l.name);
  }

  fs::create_directories(o.out);
  const std::string stem = (fs::path(o.out) / (o.primitive + "_" + o.distribution)).string();
  const std::string episodes_path = stem + ".episodes.csv";
  const std::string header = data::held_out_csv_header(names);
  std::map<int, data::HeldOutEpisode> done = read_episodes(episodes_path, header, names.size());
  std::vector<std::uint32_t> todo;
  for (int j = 0; j < config.episodes; ++j) {
    if (!done.count(j)) todo.push_back(static_cast<std::uint32_t>(j));
  }
  if (!o.quiet) {
    std::fprintf(stderr, "stap_data evaluate %s on the %s distribution: %zu of %d episodes to run, %zu libraries, %d "
                 "workers\n", o.primitive.c_str(), o.distribution.c_str(), todo.size(), config.episodes,
                 libraries.size(), o.workers);
  }

  if (!todo.empty()) {
    // Rewritten without any cut row, so that appended rows start on a line of their own.
    {
      std::string text = header + "\n";
      for (const auto& [j, e] : done) text += data::held_out_csv_row(e) + "\n";
      nn::write_file_atomically(episodes_path, text);
    }
    const int fd = ::open(episodes_path.c_str(), O_WRONLY | O_APPEND);
    if (fd < 0) throw std::runtime_error("cannot open " + episodes_path);
    ProgressBar bar;
    const auto start = std::chrono::steady_clock::now();
    long finished = 0, feasible = 0, search = 0;
    ProcessPoolCallbacks callbacks;
    callbacks.work = [&](const WorkerContext& context) {
      EvaluationEnvironment env = make_environment(o);  // in the child: ODE's generator is process-global
      std::uint32_t item = 0;
      while (context.next_item(item)) {
        const data::HeldOutEpisode e = data::evaluate_held_out_episode(*env.environment, env.search, skills, config,
                                                                       static_cast<int>(todo[item]));
        append_line(fd, data::held_out_csv_row(e));
        WorkerReport r;
        r.item = item;
        r.values[0] = e.feasible ? 1 : 0;
        r.values[1] = e.search_executions;
        context.report(r);
      }
      return 0;
    };
    callbacks.on_report = [&](const WorkerReport& r) {
      ++finished;
      feasible += r.values[0];
      search += r.values[1];
    };
    callbacks.on_tick = [&](bool final) {
      if (o.quiet) return;
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      char status[96];
      std::snprintf(status, sizeof status, "%.1f %% feasible, %ld searched actions", 100.0 * feasible /
                    std::max<long>(1, finished), search);
      bar.update("episodes", finished, static_cast<std::int64_t>(todo.size()), finished / std::max(seconds, 1e-9),
                 status, final);
      if (final) bar.finish();
    };
    const int failed = run_process_pool(o.workers, static_cast<std::uint32_t>(todo.size()), callbacks);
    ::close(fd);
    if (failed > 0) {
      std::fprintf(stderr, "stap_data evaluate: %d worker(s) failed; run the same command again to finish\n", failed);
      return 1;
    }
    done = read_episodes(episodes_path, header, names.size());
  }

  std::vector<data::HeldOutEpisode> episodes;
  std::string text = header + "\n";
  for (const auto& [j, e] : done) {
    if (j >= config.episodes) continue;
    episodes.push_back(e);
    text += data::held_out_csv_row(e) + "\n";
  }
  nn::write_file_atomically(episodes_path, text);
  const data::HeldOutSummary summary = data::summarize_held_out(episodes, names, config.calibration_bins);

  nn::Json record = nn::Json::object();
  record["primitive"] = o.primitive;
  record["distribution"] = o.distribution == "dataset" ? "dataset (symbolic states of the dataset pipeline)"
                                                       : "training (config/tasks/train_" + o.primitive + ".yaml)";
  record["config"] = nn::config_to_json(config);
  nn::Json libs = nn::Json::array();
  for (std::size_t k = 0; k < libraries.size(); ++k) {
    nn::Json l = nn::Json::object();
    l["name"] = libraries[k].name;
    l["directory"] = libraries[k].directory;
    l["revision"] = loaded[k]->revision();
    l["critic_heads"] = static_cast<long>(skills[k].skill->rollout.critics.size());
    libs.push_back(l);
  }
  record["libraries"] = libs;
  record["summary"] = summary.to_json();
  nn::write_file_atomically(stem + ".json", record.dump(2) + "\n");

  std::printf("%s, %s distribution: %d held-out episodes, %d feasible (%.1f %%; %ld searched actions, search recall "
              "%s where a library succeeded)\n",
              o.primitive.c_str(), o.distribution.c_str(), summary.episodes, summary.feasible_episodes,
              100.0 * summary.feasible_episodes / std::max(1, summary.episodes), summary.search_executions,
              percent(summary.search_recall).c_str());
  std::printf("%-12s %8s %9s %10s %10s %10s %10s\n", "library", "success", "feasible", "min-Q ECE", "min-Q AUROC",
              "mean-Q ECE", "mean-Q AUROC");
  for (const data::SkillHeldOutMetrics& m : summary.skills) {
    std::printf("%-12s %8s %9s %10s %10s %10s %10s\n", m.name.c_str(), percent(m.success_rate).c_str(),
                percent(m.feasible_success_rate).c_str(), percent(m.planner_like_min.ece).c_str(),
                percent(m.planner_like_min.auroc).c_str(), percent(m.planner_like_mean.ece).c_str(),
                percent(m.planner_like_mean.auroc).c_str());
  }
  std::printf("(success: deterministic policy; ECE/AUROC: the critic at planner-like actions, sigma %.2f)\n",
              config.planner_noise);
  return 0;
}

int data_evaluation_report(const DataEvaluationReportOptions& o) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(o.directory)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw NotFoundError("no stap_data evaluate results (*.json) in " + o.directory);
  auto cell = [](const nn::Json& v) { return v.is_null() ? std::string("—") : percent(nn::json_double(v)); };
  std::string md = "# Skills on held-out episodes\n\n`" + o.command +
                   "` from the `stap_data evaluate` results in this directory. Success: the deterministic policy; "
                   "feasible: episodes where some action succeeds (the libraries' actions, else up to the searched "
                   "actions); AUROC / ECE: clamp(min-head Q) at planner-like actions (policy mean + N(0, sigma^2)).\n\n"
                   "| primitive | distribution | episodes | feasible | search recall | library | success | "
                   "success (feasible) | AUROC | ECE |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const fs::path& f : files) {
    const nn::Json j = nn::Json::parse(nn::read_file(f.string()));
    if (!j.contains("summary") || !j.contains("primitive")) continue;  // not an evaluate result
    const nn::Json& s = j.at("summary");
    const std::string distribution = f.stem().string().substr(f.stem().string().find('_') + 1);
    for (const nn::Json& l : s.at("skills")) {
      md += "| " + j.at("primitive").get<std::string>() + " | " + distribution + " | " +
            std::to_string(nn::json_int(s.at("episodes"))) + " | " + percent(nn::json_double(s.at("feasible_fraction"))) +
            " | " + cell(s.at("search_recall")) + " | " + l.at("name").get<std::string>() + " | " + percent(nn::json_double(l.at("success_rate"))) + " | " +
            cell(l.at("feasible_success_rate")) + " | " + cell(l.at("planner_like_min_q").at("auroc")) + " | " +
            cell(l.at("planner_like_min_q").at("ece")) + " |\n";
    }
  }
  const std::string path = (fs::path(o.directory) / "skills.md").string();
  nn::write_file_atomically(path, md);
  std::printf("%s", md.c_str());
  std::fprintf(stderr, "wrote %s\n", path.c_str());
  return 0;
}

}  // namespace stap::apps
