// `stap_data generate` and `stap_data summary`: shards of labelled executions over worker processes, with a
// progress bar, resumable (a shard whose manifest exists is complete and skipped), then the per-call-type
// summary. Beside each shard, <stem>.calls.json keeps the statistics of every execution of the shard (the
// dropped failures included), which the pilot needs to size the full run.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "process_pool.hpp"
#include "progress_bar.hpp"
#include "stap_core/config.hpp"
#include "stap_data/generator.hpp"
#include "stap_data_commands.hpp"
#include "stap_nn/file_io.hpp"

namespace stap::apps {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

data::DatasetGeneratorConfig generator_config(const DataGenerateOptions& o) {
  data::DatasetGeneratorConfig c;
  if (!o.config.empty()) c = config::load_config_file<data::DatasetGeneratorConfig>(o.config);
  c.primitive = o.primitive;
  c.shard_size = o.shard_size;
  c.max_failure_fraction = o.max_failure_fraction;
  c.seed = o.seed;
  for (const std::string& kv : o.set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw cli::UsageError("--set: expected KEY=VALUE, got '" + kv + "'");
    c = config::set_config_key(c, kv.substr(0, eq), YAML::Load(kv.substr(eq + 1)));
  }
  c.validate();
  return c;
}

std::string calls_file(const std::string& stem) { return stem + ".calls.json"; }

void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out) throw nn::FileFormatError("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

/// "pick(red_box, rack)" → "pick(box, rack)": the call type the summary groups by.
std::string call_type(const std::string& call) {
  static const std::regex box("(blue|red|yellow|cyan)_box");
  return std::regex_replace(call, box, "box");
}

struct TypeStatistics {
  long executions = 0, successes = 0, scene_failures = 0, kept = 0;
  std::map<std::string, long> failures;
};

/// Aggregates the shards' call statistics by call type; prints the table and writes DIR/PRIMITIVE/summary.json.
int summarise(const std::string& data_dir, const std::string& primitive, bool verify) {
  const std::vector<std::string> stems = nn::list_dataset_shards(data_dir, primitive);
  std::map<std::string, TypeStatistics> types;
  long samples = 0, successes = 0;
  for (const std::string& stem : stems) {
    const nn::DatasetShardInfo info = verify ? nn::read_dataset_shard(stem, primitive).info
                                             : nn::read_dataset_shard_info(stem, primitive);
    std::ifstream in(calls_file(stem));
    if (!in) throw nn::FileFormatError(calls_file(stem) + ": missing (written with the shard; regenerate it)");
    Json file;
    try {
      file = Json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw nn::FileFormatError(calls_file(stem) + ": not JSON: " + e.what());
    }
    samples += file.at("kept").get<long>();
    successes += file.at("successes").get<long>();
    for (const Json& row : file.at("calls")) {
      TypeStatistics& t = types[call_type(row.at("call").get<std::string>())];
      t.executions += row.at("executions").get<long>();
      t.successes += row.at("successes").get<long>();
      t.scene_failures += row.at("scene_failures").get<long>();
      for (const auto& [reason, n] : row.at("failures").items()) t.failures[reason] += n.get<long>();
    }
    (void)info;
  }
  std::printf("%s: %zu shards, %ld samples, %.1f %% successes (in %s)\n", primitive.c_str(), stems.size(), samples,
              samples > 0 ? 100.0 * successes / samples : 0.0, (fs::path(data_dir) / primitive).c_str());
  std::printf("%-22s %10s %9s %8s  %s\n", "call type", "executions", "success", "no scene", "failures (most frequent first)");
  Json summary = Json::object();
  summary["primitive"] = primitive;
  summary["shards"] = stems.size();
  summary["samples"] = samples;
  summary["successes"] = successes;
  summary["call_types"] = Json::object();
  for (const auto& [type, t] : types) {
    std::vector<std::pair<long, std::string>> order;
    for (const auto& [reason, n] : t.failures) order.push_back({-n, reason});
    std::sort(order.begin(), order.end());
    std::string why;
    for (std::size_t i = 0; i < order.size() && i < 4; ++i) {
      why += order[i].second + " " + std::to_string(-order[i].first) + "  ";
    }
    const long judged = t.executions - t.scene_failures;
    std::printf("%-22s %10ld %9.3f %8ld  %s\n", type.c_str(), t.executions,
                judged > 0 ? static_cast<double>(t.successes) / judged : 0.0, t.scene_failures, why.c_str());
    Json row;
    row["executions"] = t.executions;
    row["successes"] = t.successes;
    row["success_rate"] = judged > 0 ? static_cast<double>(t.successes) / judged : 0.0;
    row["scene_failures"] = t.scene_failures;
    row["failures"] = t.failures;
    summary["call_types"][type] = row;
  }
  write_text_atomically((fs::path(data_dir) / primitive / "summary.json").string(), summary.dump(2) + "\n");
  return 0;
}

enum ReportField { kKept, kExecutions, kSuccesses, kDone };

/// A complete shard is kept only if it was generated with these settings and this action sampler: a dataset
/// must not mix shards of two configurations. Nothing is deleted; the user chooses.
/// @throws nn::FileFormatError naming the shard's manifest and the first setting that differs.
void refuse_other_settings(const std::string& stem, const std::string& primitive,
                           const data::DatasetGeneratorConfig& config) {
  Json recorded = nn::read_dataset_shard_info(stem, primitive).generator;
  if (!recorded.contains("action_sampler")) recorded["action_sampler"] = 1;  // written before it was recorded
  const Json expected = data::generator_manifest(config);
  if (recorded == expected) return;
  std::string difference;
  for (const auto& [key, value] : expected.items()) {
    const bool same = recorded.contains(key) && recorded.at(key) == value;
    if (!same) {
      difference = "generator." + key + " is " + (recorded.contains(key) ? recorded.at(key).dump() : "absent") +
                   " there, " + value.dump() + " here";
      break;
    }
  }
  if (difference.empty()) difference = "its generator block has settings this build does not know";
  throw nn::FileFormatError(stem + ".json was generated with other settings (" + difference +
                            "); move the shard away or generate into another --out");
}

}  // namespace

int data_generate(const DataGenerateOptions& o) {
  const data::DatasetGeneratorConfig config = generator_config(o);
  const fs::path dir = fs::path(o.out) / o.primitive;
  fs::create_directories(dir);
  std::vector<std::uint32_t> todo;
  for (std::uint64_t k = o.shards.first; k < o.shards.last; ++k) {
    const std::string stem = nn::dataset_shard_stem(o.out, o.primitive, static_cast<std::uint32_t>(k));
    if (!nn::dataset_shard_complete(stem)) {
      todo.push_back(static_cast<std::uint32_t>(k));
    } else {
      refuse_other_settings(stem, o.primitive, config);
    }
  }
  const long total = static_cast<long>(todo.size()) * config.shard_size;
  std::printf("stap_data generate %s: %zu of %llu shards to generate (%d samples each) in %s, %d workers\n",
              o.primitive.c_str(), todo.size(), static_cast<unsigned long long>(o.shards.size()), config.shard_size,
              dir.c_str(), o.workers);
  std::fflush(stdout);

  // Latest counters per shard, from the workers' reports.
  std::map<std::uint32_t, WorkerReport> latest;
  ProgressBar bar;
  const auto started = std::chrono::steady_clock::now();
  ProcessPoolCallbacks callbacks;
  callbacks.work = [&](const WorkerContext& worker) {
    data::ShardGenerator generator(config);
    std::uint32_t item = 0;
    while (worker.next_item(item)) {
      const std::uint32_t shard = todo.at(item);
      const auto send = [&](const data::ShardProgress& p, bool done) {
        WorkerReport r;
        r.item = item;
        r.values = {p.kept, p.executions, p.successes, done ? 1 : 0, 0, 0};
        worker.report(r);
      };
      data::GeneratedShard result = generator.generate(shard, [&](const data::ShardProgress& p) { send(p, false); });
      const std::string stem = nn::dataset_shard_stem(o.out, o.primitive, shard);
      Json calls;
      calls["shard_index"] = shard;
      calls["kept"] = result.progress.kept;
      calls["successes"] = result.progress.successes;
      calls["executions"] = result.progress.executions;
      calls["dropped_failures"] = result.progress.dropped_failures;
      calls["scene_failures"] = result.progress.scene_failures;
      calls["seconds"] = result.progress.seconds;
      calls["scene_seconds"] = result.progress.scene_seconds;
      calls["execute_seconds"] = result.progress.execute_seconds;
      calls["calls"] = data::call_statistics_json(result);
      // The statistics first, the shard (its manifest last) after: a complete shard always has them.
      write_text_atomically(calls_file(stem), calls.dump(1) + "\n");
      nn::write_dataset_shard(stem, result.info, result.samples);
      send(result.progress, true);
    }
    return 0;
  };
  callbacks.on_report = [&](const WorkerReport& r) { latest[r.item] = r; };
  callbacks.on_tick = [&](bool final) {
    if (o.quiet) return;
    long kept = 0, executions = 0, successes = 0, done = 0;
    for (const auto& [item, r] : latest) {
      kept += r.values[kKept];
      executions += r.values[kExecutions];
      successes += r.values[kSuccesses];
      done += r.values[kDone];
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double rate = elapsed > 0 ? kept / elapsed : 0.0;
    char status[160];
    std::snprintf(status, sizeof(status), "%ld/%zu shards, %.0f executions/s, %.1f %% kept successes", done,
                  todo.size(), elapsed > 0 ? executions / elapsed : 0.0, kept > 0 ? 100.0 * successes / kept : 0.0);
    bar.update("samples", kept, total, rate, status, final);
  };
  const int failed = todo.empty() ? 0 : run_process_pool(o.workers, static_cast<std::uint32_t>(todo.size()), callbacks);
  if (!o.quiet && !todo.empty()) bar.finish();
  long executions = 0;
  for (const auto& [item, r] : latest) executions += r.values[kExecutions];
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!todo.empty()) {
    std::printf("%ld executions in %.1f s: %.1f executions/s over %d workers\n", executions, elapsed,
                elapsed > 0 ? executions / elapsed : 0.0, std::min<int>(o.workers, static_cast<int>(todo.size())));
  }
  summarise(o.out, o.primitive, false);
  if (failed > 0) {
    std::fprintf(stderr, "%d worker(s) failed; re-run the same command to resume\n", failed);
    return 1;
  }
  return 0;
}

int data_summary(const DataSummaryOptions& o) { return summarise(o.data, o.primitive, o.verify); }

}  // namespace stap::apps
