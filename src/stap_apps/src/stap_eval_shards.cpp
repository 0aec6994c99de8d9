#include "stap_eval_shards.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>

#include "stap_nn/file_io.hpp"

namespace stap::apps {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "stap_eval shard";
constexpr int kVersion = 1;

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0) return "host";
  return name;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string describe(const ShardWork& w) {
  std::string tasks, methods;
  for (const auto& t : w.tasks) tasks += (tasks.empty() ? "" : ",") + t;
  for (const auto& m : w.methods) methods += (methods.empty() ? "" : ",") + m;
  return "tasks " + tasks + ", methods " + methods + ", instances " + std::to_string(w.first_instance) + "-" +
         std::to_string(w.first_instance + w.instances - 1) + ", preset " + w.preset;
}

// The rename of a directory is durable only once its parent directory is synced.
void sync_directory(const fs::path& directory) {
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

ShardError shard_error(const std::string& directory, const std::string& what) {
  return ShardError("shard " + directory + " " + what);
}

}  // namespace

bool same_work(const ShardWork& a, const ShardWork& b) {
  return a.tasks == b.tasks && a.methods == b.methods && a.first_instance == b.first_instance &&
         a.instances == b.instances && a.preset == b.preset;
}

void sort_episodes(std::vector<EpisodeRecord>& records) {
  std::stable_sort(records.begin(), records.end(), [](const EpisodeRecord& a, const EpisodeRecord& b) {
    return std::tie(a.task, a.method, a.instance) < std::tie(b.task, b.method, b.instance);
  });
}

std::set<EpisodeKey> work_keys(const ShardWork& work) {
  std::set<EpisodeKey> keys;
  for (const std::string& t : work.tasks) {
    for (const std::string& m : work.methods) {
      for (int i = work.first_instance; i < work.first_instance + work.instances; ++i) keys.insert({t, m, i});
    }
  }
  return keys;
}

Shard read_shard(const std::string& directory) {
  if (!fs::is_directory(directory)) throw shard_error(directory, "is missing");
  const fs::path dir(directory);
  if (!fs::exists(dir / kShardMarker)) {
    throw shard_error(directory, std::string("is incomplete: no ") + kShardMarker + " (run the shard again)");
  }
  Shard shard;
  shard.directory = directory;
  nlohmann::json marker;
  std::string recorded_checksum;
  long recorded_rows = 0;
  std::uintmax_t recorded_bytes = 0;
  try {
    marker = nlohmann::json::parse(nn::read_file((dir / kShardMarker).string()));
    if (marker.at("format").get<std::string>() != kFormat || marker.at("version").get<int>() != kVersion) {
      throw ShardError("not a version-1 stap_eval shard marker");
    }
    shard.work.tasks = marker.at("tasks").get<std::vector<std::string>>();
    shard.work.methods = marker.at("methods").get<std::vector<std::string>>();
    shard.work.first_instance = marker.at("first_instance").get<int>();
    shard.work.instances = marker.at("instances").get<int>();
    shard.work.preset = marker.at("preset").get<std::string>();
    recorded_rows = marker.at("rows").get<long>();
    recorded_bytes = marker.at("episodes_bytes").get<std::uintmax_t>();
    recorded_checksum = marker.at("episodes_fnv1a64").get<std::string>();
    for (const auto& s : marker.at("skipped")) {
      shard.skipped.push_back({s.at("task").get<std::string>(), s.at("method").get<std::string>(),
                               s.at("instance").get<int>(), s.at("reason").get<std::string>()});
    }
  } catch (const std::exception& e) {
    throw shard_error(directory, std::string("is corrupt: ") + kShardMarker + ": " + e.what());
  }
  const fs::path episodes = dir / kShardEpisodes;
  std::string text;
  try {
    text = nn::read_file(episodes.string());
  } catch (const std::exception& e) {
    throw shard_error(directory, std::string("is corrupt: ") + e.what());
  }
  const std::string checksum = nn::fnv1a64_hex(text.data(), text.size());
  if (text.size() != recorded_bytes || checksum != recorded_checksum) {
    throw shard_error(directory, std::string("is corrupt: ") + kShardEpisodes + " has " + std::to_string(text.size()) +
                                     " bytes, checksum " + checksum + "; " + kShardMarker + " records " +
                                     std::to_string(recorded_bytes) + " bytes, checksum " + recorded_checksum);
  }
  try {
    shard.records = read_episode_csv(episodes.string());
  } catch (const std::exception& e) {
    throw shard_error(directory, std::string("is corrupt: ") + e.what());
  }
  if (static_cast<long>(shard.records.size()) != recorded_rows) {
    throw shard_error(directory, "is corrupt: " + std::to_string(shard.records.size()) + " rows, " + kShardMarker +
                                     " records " + std::to_string(recorded_rows));
  }
  // Rows and skipped episodes together must be the work, each episode once.
  std::set<EpisodeKey> expected = work_keys(shard.work);
  const std::size_t total = expected.size();
  auto take = [&](const EpisodeKey& key) {
    if (expected.erase(key) == 0) {
      throw shard_error(directory, "is corrupt: episode " + std::get<0>(key) + "/" + std::get<1>(key) + "/" +
                                       std::to_string(std::get<2>(key)) + " is outside its work or there twice");
    }
  };
  for (const EpisodeRecord& r : shard.records) take({r.task, r.method, r.instance});
  for (const SkippedEpisode& s : shard.skipped) take({s.task, s.method, s.instance});
  if (!expected.empty()) {
    throw shard_error(directory, "is corrupt: " + std::to_string(expected.size()) + " of its " +
                                     std::to_string(total) + " episodes have no row (" + describe(shard.work) + ")");
  }
  return shard;
}

bool install_shard(const std::string& directory, const ShardWork& work, std::vector<EpisodeRecord> records,
                   const std::vector<SkippedEpisode>& skipped, const std::string& command) {
  sort_episodes(records);
  std::string text = episode_csv_header() + "\n";
  for (const EpisodeRecord& r : records) text += to_csv_row(r) + "\n";
  nlohmann::json marker{{"format", kFormat},
                        {"version", kVersion},
                        {"tasks", work.tasks},
                        {"methods", work.methods},
                        {"first_instance", work.first_instance},
                        {"instances", work.instances},
                        {"preset", work.preset},
                        {"rows", records.size()},
                        {"episodes_bytes", text.size()},
                        {"episodes_fnv1a64", nn::fnv1a64_hex(text.data(), text.size())},
                        {"skipped", nlohmann::json::array()},
                        {"command", command},
                        {"host", host_name()},
                        {"finished_utc", utc_now()}};
  for (const SkippedEpisode& s : skipped) {
    marker["skipped"].push_back({{"task", s.task}, {"method", s.method}, {"instance", s.instance}, {"reason", s.reason}});
  }

  fs::path target = fs::absolute(directory).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/s0/" as typed with completion
  const fs::path parent = target.parent_path();
  fs::create_directories(parent);
  const fs::path staging =
      parent / ("." + target.filename().string() + ".tmp." + host_name() + "." + std::to_string(::getpid()));
  fs::remove_all(staging);
  fs::create_directories(staging);
  nn::write_file_atomically((staging / kShardEpisodes).string(), text);
  nn::write_file_atomically((staging / kShardMarker).string(), marker.dump(2) + "\n");

  for (int attempt = 0; attempt < 3; ++attempt) {
    // rename(2) replaces an empty directory and refuses a non-empty one: the first finished run wins.
    if (::rename(staging.c_str(), target.c_str()) == 0) {
      sync_directory(parent);
      return true;
    }
    if (errno != ENOTEMPTY && errno != EEXIST) {
      const std::string why = std::strerror(errno);
      fs::remove_all(staging);
      throw shard_error(directory, "could not be installed: rename from " + staging.string() + ": " + why);
    }
    std::optional<Shard> existing;
    try {
      existing = read_shard(target.string());
    } catch (const ShardError&) {
    }
    if (existing) {
      fs::remove_all(staging);
      if (!same_work(existing->work, work)) {
        throw shard_error(directory, "already holds other work (" + describe(existing->work) + ")");
      }
      return false;
    }
    // Not a readable shard (a copy cut short, a hand edit): kept aside for a look, not deleted.
    fs::rename(target, target.string() + ".corrupt." + std::to_string(::getpid()));
  }
  fs::remove_all(staging);
  throw shard_error(directory, "could not be installed: it kept changing while this run installed its own");
}

}  // namespace stap::apps
