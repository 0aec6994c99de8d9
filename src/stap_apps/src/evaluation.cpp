#include "evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "stap_nn/file_io.hpp"
#include "stap_planning/execution.hpp"
#include "stap_sim/simulator.hpp"
#include "stap_sim/simulator_task.hpp"

namespace stap::apps {

namespace {

const std::vector<std::string> kColumns{"task", "method", "instance", "seed", "skeleton_length", "success",
                                        "subgoal_completion", "predicted_success", "first_plan_predicted_success",
                                        "first_plan_time_s", "first_plan_status", "steps_executed", "failed_step",
                                        "failure_reason", "rewards", "wall_time_s", "failure_message"};

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, separator)) out.push_back(field);
  if (!line.empty() && line.back() == separator) out.emplace_back();
  return out;
}

std::string fixed(double v, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

}  // namespace

std::string episode_csv_header() {
  std::string out;
  for (const std::string& c : kColumns) out += (out.empty() ? "" : ",") + c;
  return out;
}

std::string to_csv_row(const EpisodeRecord& r) {
  std::ostringstream o;
  o << r.task << ',' << r.method << ',' << r.instance << ',' << r.seed << ',' << r.skeleton_length << ','
    << (r.success ? 1 : 0) << ',' << fixed(r.subgoal_completion) << ',' << fixed(r.predicted_success) << ','
    << fixed(r.first_plan_predicted_success) << ',' << fixed(r.first_plan_time_s) << ',' << r.first_plan_status << ','
    << r.steps_executed << ',' << r.failed_step << ',' << r.failure_reason << ',' << r.rewards << ','
    << fixed(r.wall_time_s, 3) << ',' << r.failure_message;
  return o.str();
}

std::vector<EpisodeRecord> read_episode_csv(const std::string& path) {
  std::vector<EpisodeRecord> out;
  std::ifstream in(path);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line.rfind("task,", 0) == 0) continue;
    std::vector<std::string> f = split(line, ',');
    if (f.size() == kColumns.size() - 1) f.emplace_back();  // the layout before failure_message
    if (f.size() != kColumns.size()) {
      // A worker killed mid-write leaves at most a truncated last line: skip it (it is re-run).
      if (in.peek() == EOF) break;
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected " + std::to_string(kColumns.size()) +
                               " fields, got " + std::to_string(f.size()));
    }
    try {
      EpisodeRecord r;
      r.task = f[0];
      r.method = f[1];
      r.instance = std::stoi(f[2]);
      r.seed = std::stoull(f[3]);
      r.skeleton_length = std::stoi(f[4]);
      r.success = f[5] == "1";
      r.subgoal_completion = std::stod(f[6]);
      r.predicted_success = std::stod(f[7]);
      r.first_plan_predicted_success = std::stod(f[8]);
      r.first_plan_time_s = std::stod(f[9]);
      r.first_plan_status = f[10];
      r.steps_executed = std::stoi(f[11]);
      r.failed_step = std::stoi(f[12]);
      r.failure_reason = f[13];
      r.rewards = f[14];
      r.wall_time_s = std::stod(f[15]);
      r.failure_message = f[16];
      out.push_back(std::move(r));
    } catch (const std::logic_error&) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": malformed number in '" + line + "'");
    }
  }
  return out;
}

EpisodeRecord run_episode(sim::SceneGenerator& generator, const std::string& method, int instance,
                          const EvaluationContext& context) {
  const auto started = std::chrono::steady_clock::now();
  EpisodeRecord record;
  record.task = generator.task().name;
  record.method = method;
  record.instance = instance;

  sim::GeneratedScene scene;
  for (int attempt = 0;; ++attempt) {
    record.seed = static_cast<std::uint64_t>(instance) + 100000ull * static_cast<std::uint64_t>(attempt);
    try {
      scene = generator.generate(record.seed);
      break;
    } catch (const sim::SceneGenerationError&) {
      if (attempt == 4) throw;
    }
  }
  sim::Simulator simulator;
  simulator.restore(scene.snapshot);
  simulator.set_seed(record.seed);
  sim::SimulatorTask world(simulator);

  planning::LibrarySkillModels models(*context.library, context.pool);
  std::unique_ptr<planning::Planner> planner = planning::make_planner(method, context.preset, models, &world);
  const std::vector<SkeletonStep> skeleton = sim::skeleton_steps(scene.skeleton);
  planning::ExecutionOptions options;
  options.closed_loop = !planning::method_uses_simulator(method);
  options.seed = record.seed;
  const planning::EpisodeResult episode = planning::execute_skeleton(world, models, *planner, skeleton, options);

  record.skeleton_length = episode.skeleton_length;
  record.success = episode.success();
  record.subgoal_completion = episode.subgoal_completion();
  record.predicted_success = options.closed_loop ? episode.predicted_success() : episode.first_plan.predicted_success;
  record.first_plan_predicted_success = episode.first_plan.predicted_success;
  record.first_plan_time_s = episode.first_plan.planning_time_s;
  record.first_plan_status = planning::asString(episode.first_plan.status);
  record.steps_executed = static_cast<int>(episode.steps.size());
  for (const planning::ExecutedStep& s : episode.steps) {
    record.rewards += (record.rewards.empty() ? "" : " ") + std::to_string(static_cast<int>(std::lround(s.reward)));
  }
  if (!episode.steps.empty() && episode.steps.back().reward < 0.5) {
    record.failed_step = record.steps_executed - 1;
    record.failure_reason = episode.steps.back().failure_reason;
    record.failure_message = episode.steps.back().failure_message;
    std::replace(record.failure_message.begin(), record.failure_message.end(), ',', ';');
    std::replace(record.failure_message.begin(), record.failure_message.end(), '\n', ' ');
  } else if (!record.success) {
    record.failed_step = record.steps_executed;
    record.failure_reason = "planning_failed";
  }
  record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return record;
}

std::pair<double, double> wilson_interval(int successes, int n) {
  const double z = 1.959963984540054;
  const double p = static_cast<double>(successes) / n;
  const double denominator = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denominator;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::vector<SummaryRow> summarize(const std::vector<EpisodeRecord>& records) {
  std::vector<std::string> tasks, methods;
  for (const EpisodeRecord& r : records) {
    if (std::find(tasks.begin(), tasks.end(), r.task) == tasks.end()) tasks.push_back(r.task);
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  }
  // Methods in the order of the reference's figures (planner_methods()), whatever order they ran in.
  const std::vector<std::string>& known = planning::planner_methods();
  const auto rank = [&](const std::string& m) { return std::find(known.begin(), known.end(), m) - known.begin(); };
  std::stable_sort(methods.begin(), methods.end(), [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
  std::vector<SummaryRow> rows;
  for (const std::string& task : tasks) {
    for (const std::string& method : methods) {
      SummaryRow row;
      row.task = task;
      row.method = method;
      int successes = 0, agreements = 0;
      std::vector<double> times;
      for (const EpisodeRecord& r : records) {
        if (r.task != task || r.method != method) continue;
        ++row.episodes;
        successes += r.success ? 1 : 0;
        agreements += ((r.first_plan_predicted_success >= 0.5) == r.success) ? 1 : 0;
        row.subgoal_completion += r.subgoal_completion;
        row.predicted_success += r.predicted_success;
        times.push_back(r.first_plan_time_s);
        if (r.failed_step >= 0) ++row.failures["step " + std::to_string(r.failed_step + 1) + ": " + r.failure_reason];
      }
      if (row.episodes == 0) continue;
      row.success_rate = static_cast<double>(successes) / row.episodes;
      std::tie(row.success_low, row.success_high) = wilson_interval(successes, row.episodes);
      row.subgoal_completion /= row.episodes;
      row.predicted_success /= row.episodes;
      row.prediction_agreement = static_cast<double>(agreements) / row.episodes;
      row.plan_time_median_s = quantile(times, 0.5);
      row.plan_time_p90_s = quantile(times, 0.9);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

namespace {

std::string failures_text(const SummaryRow& row, const std::string& separator) {
  std::vector<std::pair<std::string, int>> sorted(row.failures.begin(), row.failures.end());
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string out;
  for (const auto& [what, count] : sorted) out += (out.empty() ? "" : separator) + what + " ×" + std::to_string(count);
  return out;
}

}  // namespace

void write_summary_csv(const std::string& path, const std::vector<SummaryRow>& rows) {
  std::ostringstream o;
  o << "task,method,episodes,task_success,success_ci_low,success_ci_high,subgoal_completion,predicted_success,"
       "plan_time_median_s,plan_time_p90_s,prediction_agreement,failures\n";
  for (const SummaryRow& r : rows) {
    o << r.task << ',' << r.method << ',' << r.episodes << ',' << fixed(r.success_rate, 4) << ','
      << fixed(r.success_low, 4) << ',' << fixed(r.success_high, 4) << ',' << fixed(r.subgoal_completion, 4) << ','
      << fixed(r.predicted_success, 4) << ',' << fixed(r.plan_time_median_s, 4) << ',' << fixed(r.plan_time_p90_s, 4)
      << ',' << fixed(r.prediction_agreement, 4) << ',' << failures_text(r, "; ") << '\n';
  }
  nn::write_file_atomically(path, o.str());
}

void write_summary_markdown(const std::string& path, const std::vector<SummaryRow>& rows, const std::string& command) {
  std::ostringstream o;
  o << "# Planning evaluation\n\nProduced by `" << command << "`.\n\n"
    << "Task success with its 95 % Wilson interval; sub-goal completion (Σ rewards / skeleton length); predicted "
       "success (closed loop: ∏ predicted Q of the executed steps); planning time of the first full plan.\n\n"
    << "| task | method | n | task success [95 % CI] | sub-goal | predicted | plan time median / p90 | most frequent "
       "failures |\n|---|---|---|---|---|---|---|---|\n";
  for (const SummaryRow& r : rows) {
    std::string failures = failures_text(r, ", ");
    if (failures.size() > 120) failures = failures.substr(0, failures.rfind(',', 117)) + ", …";
    o << "| " << r.task << " | " << r.method << " | " << r.episodes << " | " << fixed(r.success_rate, 2) << " ["
      << fixed(r.success_low, 2) << ", " << fixed(r.success_high, 2) << "] | " << fixed(r.subgoal_completion, 2)
      << " | " << fixed(r.predicted_success, 2) << " | " << fixed(r.plan_time_median_s, 2) << " / "
      << fixed(r.plan_time_p90_s, 2) << " s | " << failures << " |\n";
  }
  nn::write_file_atomically(path, o.str());
}

}  // namespace stap::apps
