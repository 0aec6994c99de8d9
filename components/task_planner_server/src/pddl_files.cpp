#include "task_planner_server/pddl_files.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "stap_core/data_directory.hpp"
#include "stap_core/errors.hpp"

namespace task_planner_server {

namespace fs = std::filesystem;

namespace {

fs::path source_pddl_dir() {
#ifdef TASK_PLANNER_SOURCE_PDDL_DIR
  return fs::path(TASK_PLANNER_SOURCE_PDDL_DIR);
#else
  return {};
#endif
}

void check_name(const std::string& name, const std::string& what) {
  const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!plain) throw stap::InvalidArgumentError(what + " '" + name + "': give a name of config/pddl (letters, digits, _ and -), not a path");
}

std::vector<std::string> stems(const fs::path& dir, const std::string& extension) {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == extension) out.push_back(entry.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The TAMP keys are removed line by line (a removed line becomes a comment, so that stap_sim's messages keep
// their line numbers); a key's continuation lines (indented, or blank) go with it.
std::string without_keys(const std::string& text, const std::set<std::string>& keys) {
  std::istringstream in(text);
  std::string line, out;
  bool dropping = false;
  while (std::getline(in, line)) {
    const bool top_level = !line.empty() && line[0] != ' ' && line[0] != '\t' && line[0] != '#';
    if (top_level) {
      const std::string key = line.substr(0, line.find(':'));
      dropping = keys.count(key) > 0;
    }
    out += (dropping ? std::string("#") : line) + "\n";
  }
  return out;
}

}  // namespace

fs::path resolve_pddl_dir(const fs::path& explicit_dir) {
  return stap::resolve_data_directory(
      explicit_dir, {"PDDL files", "STAP_PDDL_DIR",
                     stap::installed_data_directory(reinterpret_cast<const void*>(&resolve_pddl_dir),
                                                    "task_planner_server", "pddl"),
                     source_pddl_dir()});
}

std::vector<std::string> list_pddl(const fs::path& dir) { return stems(resolve_pddl_dir(dir), ".pddl"); }

std::vector<std::string> list_tamp_problems(const fs::path& dir) { return stems(resolve_pddl_dir(dir), ".yaml"); }

std::string read_pddl(const std::string& name, const fs::path& dir) {
  check_name(name, "PDDL file");
  const fs::path root = resolve_pddl_dir(dir);
  const fs::path file = root / (name + ".pddl");
  if (!fs::is_regular_file(file)) {
    throw stap::NotFoundError("no PDDL file '" + name + "' in " + root.string() + " (there: " +
                              joined(stems(root, ".pddl")) + ")");
  }
  return read_file(file);
}

TampProblem parse_tamp_problem(const std::string& yaml_text, const std::string& source) {
  auto fail = [&](const YAML::Node& node, const std::string& message) -> void {
    const int line = node.IsDefined() ? node.Mark().line + 1 : 0;
    throw stap::sim::TaskSpecError(source + ":" + std::to_string(line) + ": " + message);
  };
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw stap::sim::TaskSpecError(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) fail(root, "expected a map of keys");
  TampProblem problem;
  problem.source = source;
  for (const char* forbidden : {"skeleton", "variants", "groups"}) {
    if (root[forbidden]) {
      fail(root[forbidden], std::string("'") + forbidden +
                                "': a TAMP problem gives a goal instead of a skeleton and has one variant");
    }
  }
  for (const char* required : {"name", "domain", "goal", "objects"}) {
    if (!root[required] || (!root[required].IsScalar() && std::string(required) != "objects")) {
      fail(root, std::string("missing '") + required + "' (a TAMP problem has name, domain, goal, objects, initial_state)");
    }
  }
  problem.name = root["name"].as<std::string>();
  problem.domain = root["domain"].as<std::string>();
  problem.goal = root["goal"].as<std::string>();
  if (root["description"]) problem.description = root["description"].as<std::string>();
  if (root["max_depth"]) {
    try {
      problem.max_depth = root["max_depth"].as<int>();
    } catch (const YAML::Exception&) {
      fail(root["max_depth"], "max_depth: expected an integer");
    }
    if (problem.max_depth < 1 || problem.max_depth > 16) fail(root["max_depth"], "max_depth: expected 1..16");
  }
  // The placeholder skeleton of the scene: pick the first object that is not the table.
  std::string first;
  for (const YAML::Node& o : root["objects"]) {
    const std::string name = o.IsMap() ? o["name"].as<std::string>("") : o.as<std::string>("");
    if (name != "table" && first.empty()) first = name;
  }
  if (first.empty()) fail(root["objects"], "objects: the scene needs an object besides the table");
  problem.scene_yaml = without_keys(yaml_text, {"domain", "goal", "max_depth"}) +
                       "skeleton: [pick(" + first + ", table)]  # placeholder: the goal decides the skeleton\n";
  problem.scene = stap::sim::parse_task_spec(problem.scene_yaml, source);
  for (stap::sim::TaskVariant& v : problem.scene.variants) v.skeleton.clear();
  return problem;
}

TampProblem load_tamp_problem(const std::string& name, const fs::path& dir) {
  check_name(name, "TAMP problem");
  const fs::path root = resolve_pddl_dir(dir);
  const fs::path file = root / (name + ".yaml");
  if (!fs::is_regular_file(file)) {
    throw stap::NotFoundError("no TAMP problem '" + name + "' in " + root.string() + " (there: " +
                              joined(stems(root, ".yaml")) + ")");
  }
  TampProblem problem = parse_tamp_problem(read_file(file), file.string());
  if (problem.name != name) {
    throw stap::sim::TaskSpecError(file.string() + ":1: name '" + problem.name + "' must be the file name '" + name + "'");
  }
  return problem;
}

}  // namespace task_planner_server
