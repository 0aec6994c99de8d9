#include "stap_sim/task_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "stap_core/data_directory.hpp"
#include "stap_sim/scene.hpp"

namespace stap::sim {
namespace {

namespace fs = std::filesystem;

const std::vector<std::pair<std::string, ObjectKind>>& catalogue() {
  static const std::vector<std::pair<std::string, ObjectKind>> entries{
      {"table", ObjectKind::kTable},    {"rack", ObjectKind::kRack},        {"hook", ObjectKind::kHook},
      {"blue_box", ObjectKind::kBox},   {"red_box", ObjectKind::kBox},      {"yellow_box", ObjectKind::kBox},
      {"cyan_box", ObjectKind::kBox}};
  return entries;
}

std::string join(const std::vector<std::string>& items, const char* separator = ", ") {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : separator) + s;
  return out;
}

bool is_identifier(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

const std::set<std::string> kZonePredicates{"inworkspace",     "beyondworkspace", "inoperationalzone",
                                            "inobstructionzone", "incollisionzone", "inoodzone"};

/// Builds "<source>:<line>: <where>: <what>" errors.
class Reporter {
 public:
  explicit Reporter(std::string source) : source_(std::move(source)) {}

  static int line_of(const YAML::Node& node) {
    if (!node.IsDefined()) return 0;
    const YAML::Mark mark = node.Mark();
    return mark.line >= 0 ? mark.line + 1 : 0;
  }

  [[noreturn]] void fail(int line, const std::string& where, const std::string& what) const {
    std::string message = source_;
    if (line > 0) message += ":" + std::to_string(line);
    message += ": ";
    if (!where.empty()) message += where + ": ";
    throw TaskSpecError(message + what);
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& where, const std::string& what) const {
    fail(line_of(node), where, what);
  }

  void only_keys(const YAML::Node& map, const std::string& where, const std::set<std::string>& allowed) const {
    for (const auto& entry : map) {
      const std::string key = entry.first.Scalar();
      if (!allowed.count(key)) {
        fail(entry.first, where, "unknown key '" + key + "' (allowed: " + join({allowed.begin(), allowed.end()}) + ")");
      }
    }
  }

  std::string scalar(const YAML::Node& node, const std::string& where) const {
    if (!node.IsScalar()) fail(node, where, "expected a string");
    return node.Scalar();
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  if (node.IsNull()) return "null";
  return "nothing";
}

// ---- skill signatures -------------------------------------------------------------------------------

std::string check_action(const SkeletonAction& a, const TaskSpec& spec) {
  const int n = static_cast<int>(a.args.size());
  const char* skill = to_string(a.skill);
  if (n < min_arguments(a.skill) || n > max_arguments(a.skill)) {
    return std::string(skill) + " takes " + std::to_string(min_arguments(a.skill)) +
           (a.skill == Skill::kPush ? " or 3" : "") + " arguments, got " + std::to_string(n);
  }
  std::vector<const ObjectSlot*> slots;
  for (int i = 0; i < n; ++i) {
    const ObjectSlot* slot = spec.find_slot(a.args[i]);
    if (slot == nullptr) return "unknown object '" + a.args[i] + "'";
    for (int j = 0; j < i; ++j) {
      if (a.args[j] == a.args[i]) return std::string(skill) + ": '" + a.args[i] + "' is repeated";
    }
    const bool has_real = !slot->group.empty() ||
                          std::any_of(slot->variants.begin(), slot->variants.end(), [](const auto& v) { return v.has_value(); });
    if (!has_real) return "'" + a.args[i] + "' is always Null and cannot be a skill argument";
    slots.push_back(slot);
  }
  const auto kind_error = [&](int i, const std::string& must) {
    return std::string(skill) + ": argument " + std::to_string(i + 1) + " '" + a.args[i] + "' must be " + must +
           ", it is a " + to_string(slots[i]->kind);
  };
  const ObjectKind k0 = slots[0]->kind, k1 = slots[1]->kind;
  switch (a.skill) {
    case Skill::kPick:
    case Skill::kPlace:
      if (k0 == ObjectKind::kTable) return kind_error(0, "a movable object");
      if (k1 == ObjectKind::kHook) return kind_error(1, "a support (the table, a rack or a box)");
      break;
    case Skill::kPull:
    case Skill::kPush:
      if (k0 == ObjectKind::kTable || k0 == ObjectKind::kHook) return kind_error(0, "a box or a rack");
      if (k1 != ObjectKind::kHook) return kind_error(1, "a hook");
      if (n == 3 && slots[2]->kind != ObjectKind::kRack) return kind_error(2, "a rack");
      break;
  }
  return {};
}

// ---- parsing ----------------------------------------------------------------------------------------

/// The entries of a list of "name(arg, ...)" strings. In a YAML flow list ([on(a, b), free(a)]) the comma
/// inside the parentheses splits an entry in two ("on(a", "b)"); pieces are joined back until their
/// parentheses balance.
std::vector<std::pair<std::string, YAML::Node>> term_list(const Reporter& r, const YAML::Node& list,
                                                         const std::string& where) {
  std::vector<std::pair<std::string, YAML::Node>> out;
  int depth = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string piece = r.scalar(list[i], where + "[" + std::to_string(out.size()) + "]");
    if (depth > 0) {
      out.back().first += ", " + piece;
    } else {
      out.emplace_back(piece, list[i]);
    }
    for (char c : piece) depth += c == '(' ? 1 : c == ')' ? -1 : 0;
    if (depth < 0) depth = 0;
  }
  return out;
}

ObjectKind kind_or_fail(const Reporter& r, const YAML::Node& node, const std::string& where, const std::string& name) {
  const std::optional<ObjectKind> kind = catalogue_kind(name);
  if (!kind) r.fail(node, where, "unknown object '" + name + "' (catalogue: " + join(catalogue_names()) + ")");
  return *kind;
}

std::vector<ObjectGroup> parse_groups(const Reporter& r, const YAML::Node& node) {
  std::vector<ObjectGroup> groups;
  if (!node.IsDefined() || node.IsNull()) return groups;
  if (!node.IsMap()) r.fail(node, "groups", "expected a mapping of group name to {members, nulls}, got " + describe(node));
  for (const auto& entry : node) {
    ObjectGroup g;
    g.name = entry.first.Scalar();
    g.line = Reporter::line_of(entry.first);
    const std::string where = "groups." + g.name;
    if (!is_identifier(g.name)) r.fail(entry.first, where, "a group name must be an identifier");
    const YAML::Node body = entry.second;
    if (!body.IsMap()) r.fail(body, where, "expected {members: [...], nulls: N}, got " + describe(body));
    r.only_keys(body, where, {"members", "nulls"});
    const YAML::Node members = body["members"];
    if (!members.IsSequence() || members.size() == 0) r.fail(body, where, "'members' must be a non-empty list");
    std::optional<ObjectKind> kind;
    for (std::size_t i = 0; i < members.size(); ++i) {
      const std::string member_where = where + ".members[" + std::to_string(i) + "]";
      const std::string name = r.scalar(members[i], member_where);
      const ObjectKind k = kind_or_fail(r, members[i], member_where, name);
      if (k == ObjectKind::kTable) r.fail(members[i], member_where, "the table cannot be a group member");
      if (kind && *kind != k) r.fail(members[i], member_where, "all members of a group must be of one kind");
      kind = k;
      g.members.push_back(name);
    }
    if (body["nulls"].IsDefined()) {
      try {
        g.nulls = body["nulls"].as<int>();
      } catch (const YAML::Exception&) {
        r.fail(body["nulls"], where + ".nulls", "expected an integer, got " + describe(body["nulls"]));
      }
      if (g.nulls < 0) r.fail(body["nulls"], where + ".nulls", "must be >= 0");
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

ObjectSlot parse_slot(const Reporter& r, const YAML::Node& node, std::size_t index, const std::vector<ObjectGroup>& groups) {
  ObjectSlot slot;
  slot.line = Reporter::line_of(node);
  std::string where = "objects[" + std::to_string(index) + "]";
  if (node.IsScalar()) {
    slot.name = node.Scalar();
    slot.kind = kind_or_fail(r, node, where, slot.name);
    slot.variants = {slot.name};
    return slot;
  }
  if (!node.IsMap()) r.fail(node, where, "expected a catalogue name or {name, variants | group}, got " + describe(node));
  r.only_keys(node, where, {"name", "variants", "group"});
  if (!node["name"].IsDefined()) r.fail(node, where, "missing 'name'");
  slot.name = r.scalar(node["name"], where + ".name");
  where += " (" + slot.name + ")";
  if (!is_identifier(slot.name)) r.fail(node["name"], where, "an object name must be an identifier [A-Za-z0-9_]");
  const bool has_variants = node["variants"].IsDefined(), has_group = node["group"].IsDefined();
  if (has_variants == has_group) r.fail(node, where, "give exactly one of 'variants' and 'group'");
  if (has_group) {
    slot.group = r.scalar(node["group"], where + ".group");
    const auto it = std::find_if(groups.begin(), groups.end(), [&](const ObjectGroup& g) { return g.name == slot.group; });
    if (it == groups.end()) r.fail(node["group"], where, "unknown group '" + slot.group + "'");
    slot.kind = *catalogue_kind(it->members.front());
    return slot;
  }
  const YAML::Node variants = node["variants"];
  if (!variants.IsSequence() || variants.size() == 0) r.fail(node, where, "'variants' must be a non-empty list");
  std::optional<ObjectKind> kind;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string variant_where = where + ".variants[" + std::to_string(i) + "]";
    const YAML::Node v = variants[i];
    if (v.IsNull() || (v.IsScalar() && (v.Scalar() == "null" || v.Scalar() == "Null"))) {
      slot.variants.emplace_back(std::nullopt);
      continue;
    }
    const std::string name = r.scalar(v, variant_where);
    const ObjectKind k = kind_or_fail(r, v, variant_where, name);
    if (kind && *kind != k) r.fail(v, variant_where, "all variants of a slot must be of one kind");
    kind = k;
    slot.variants.emplace_back(name);
  }
  if (!kind) r.fail(node, where, "'variants' needs at least one real object (all entries are null)");
  slot.kind = *kind;
  if (slot.kind == ObjectKind::kTable && !slot.fixed()) r.fail(node, where, "the table cannot be optional");
  return slot;
}

std::vector<SkeletonAction> parse_skeleton(const Reporter& r, const YAML::Node& node, const std::string& prefix,
                                           const TaskSpec& spec) {
  if (!node.IsDefined()) r.fail(0, prefix, "missing 'skeleton'");
  if (!node.IsSequence() || node.size() == 0) r.fail(node, prefix + "skeleton", "expected a non-empty list of actions");
  std::vector<SkeletonAction> out;
  const auto terms = term_list(r, node, prefix + "skeleton");
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const std::string& text = terms[i].first;
    const YAML::Node& item = terms[i].second;
    const std::string where = prefix + "skeleton[" + std::to_string(i) + "] '" + text + "'";
    Predicate parsed;
    try {
      parsed = parse_predicate(text);
    } catch (const InvalidArgumentError& e) {
      r.fail(item, where, e.what());
    }
    const std::optional<Skill> skill = parse_skill(parsed.name);
    if (!skill) r.fail(item, where, "unknown skill '" + parsed.name + "' (known: pick, place, pull, push)");
    SkeletonAction action{*skill, parsed.args};
    const std::string error = check_action(action, spec);
    if (!error.empty()) r.fail(item, where, error);
    out.push_back(std::move(action));
  }
  return out;
}

std::vector<Predicate> parse_state(const Reporter& r, const YAML::Node& node, const std::string& prefix,
                                   const TaskSpec& spec, std::vector<int>* lines) {
  std::vector<Predicate> out;
  if (!node.IsDefined() || node.IsNull()) return out;
  if (!node.IsSequence()) r.fail(node, prefix + "initial_state", "expected a list of predicates, got " + describe(node));
  const auto kind_of = [&](const std::string& name) -> std::optional<ObjectKind> {
    const ObjectSlot* slot = spec.find_slot(name);
    if (slot == nullptr) return std::nullopt;
    return slot->kind;
  };
  const auto terms = term_list(r, node, prefix + "initial_state");
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const std::string& text = terms[i].first;
    const YAML::Node& item = terms[i].second;
    const std::string where = prefix + "initial_state[" + std::to_string(i) + "] '" + text + "'";
    Predicate p;
    try {
      p = parse_predicate(text);
    } catch (const InvalidArgumentError& e) {
      r.fail(item, where, e.what());
    }
    const std::string error = validate_predicate(p, kind_of);
    if (!error.empty()) r.fail(item, where, error);
    if (std::find(out.begin(), out.end(), p) != out.end()) r.fail(item, where, "listed twice");
    out.push_back(std::move(p));
    lines->push_back(Reporter::line_of(item));
  }
  return out;
}

// Cross-predicate rules of one variant: every present object is placed exactly once, zones need the table,
// grasp modes need inhand, parents are always present and not circular.
void check_consistency(const Reporter& r, const TaskSpec& spec, const TaskVariant& v, const std::vector<int>& lines,
                       const std::string& prefix) {
  std::map<std::string, int> placements, zones;
  std::map<std::string, std::string> parent;
  int inhand = 0;
  const auto has = [&](const std::string& name, const std::string& arg0, const std::string& arg1 = {}) {
    return std::any_of(v.initial_state.begin(), v.initial_state.end(), [&](const Predicate& p) {
      return p.name == name && p.args[0] == arg0 && (arg1.empty() || p.args[1] == arg1);
    });
  };
  for (std::size_t i = 0; i < v.initial_state.size(); ++i) {
    const Predicate& p = v.initial_state[i];
    const std::string where = prefix + "initial_state[" + std::to_string(i) + "] '" + p.to_string() + "'";
    if (p.name == "on" || p.name == "inhand") {
      if (++placements[p.args[0]] > 1) {
        r.fail(lines[i], where, "'" + p.args[0] + "' is placed twice (give one on(...) or inhand(...) per object)");
      }
    }
    if (p.name == "on") {
      const ObjectSlot& b = *spec.find_slot(p.args[1]);
      if (!b.fixed()) r.fail(lines[i], where, "the support '" + b.name + "' must be a fixed object (not optional)");
      parent[p.args[0]] = p.args[1];
    }
    if (p.name == "inhand" && ++inhand > 1) r.fail(lines[i], where, "only one object can be in hand");
    if (kZonePredicates.count(p.name)) {
      if (++zones[p.args[0]] > 1) r.fail(lines[i], where, "'" + p.args[0] + "' is given two zones");
      if (!has("on", p.args[0], "table")) r.fail(lines[i], where, "a zone needs on(" + p.args[0] + ", table)");
    }
    if ((p.name == "handlegrasp" || p.name == "upperhandlegrasp") && !has("inhand", p.args[0])) {
      r.fail(lines[i], where, "a grasp mode needs inhand(" + p.args[0] + ")");
    }
    if (p.name == "poslimit" && !has("on", p.args[0], "table")) {
      r.fail(lines[i], where, "poslimit needs on(" + p.args[0] + ", table)");
    }
    if (p.name == "infront" && !has("on", p.args[0], "table")) {
      r.fail(lines[i], where, "infront needs on(" + p.args[0] + ", table)");
    }
    if (p.name == "handlegrasp" && has("upperhandlegrasp", p.args[0])) {
      r.fail(lines[i], where, "handlegrasp and upperhandlegrasp exclude each other");
    }
  }
  for (const ObjectSlot& slot : spec.objects) {
    if (slot.kind == ObjectKind::kTable) continue;
    if (!placements.count(slot.name)) {
      r.fail(v.line ? v.line : slot.line, prefix + "initial_state",
             "object '" + slot.name + "' has no placement: add on(" + slot.name + ", SUPPORT) or inhand(" + slot.name + ")");
    }
  }
  for (const auto& [child, first] : parent) {
    std::string at = first;
    for (std::size_t depth = 0; depth <= parent.size(); ++depth) {
      if (at == child) r.fail(v.line, prefix + "initial_state", "on() predicates form a cycle through '" + child + "'");
      const auto it = parent.find(at);
      if (it == parent.end()) break;
      at = it->second;
    }
  }
}

void validate_objects(const Reporter& r, const TaskSpec& spec, const YAML::Node& objects_node) {
  std::set<std::string> names;
  int tables = 0;
  for (const ObjectSlot& slot : spec.objects) {
    if (!names.insert(slot.name).second) r.fail(slot.line, "objects", "duplicate object name '" + slot.name + "'");
    if (slot.kind == ObjectKind::kTable) ++tables;
  }
  if (tables != 1) r.fail(objects_node, "objects", "a task needs exactly one table, got " + std::to_string(tables));
  // At most kMaxObjects − 1 objects can be real at once (the observation has 8 rows with the end effector).
  int most = 0;
  for (const ObjectSlot& slot : spec.objects) {
    if (slot.group.empty()) most += std::any_of(slot.variants.begin(), slot.variants.end(), [](const auto& v) { return v.has_value(); });
  }
  for (const ObjectGroup& g : spec.groups) {
    const int slots = static_cast<int>(std::count_if(spec.objects.begin(), spec.objects.end(),
                                                     [&](const ObjectSlot& s) { return s.group == g.name; }));
    if (slots > static_cast<int>(g.members.size()) + g.nulls) {
      r.fail(g.line, "groups." + g.name, std::to_string(slots) + " slots draw from this group but it has only " +
                                             std::to_string(g.members.size()) + " members and " + std::to_string(g.nulls) +
                                             " nulls");
    }
    most += std::min(slots, static_cast<int>(g.members.size()));
  }
  if (most > kMaxObjects - 1) {
    r.fail(objects_node, "objects", "up to " + std::to_string(most) + " objects can be present at once; the simulator takes at most " +
                                        std::to_string(kMaxObjects - 1) + " (the table included)");
  }
}

}  // namespace

// ---- catalogue ----------------------------------------------------------------------------------------

const std::vector<std::string>& catalogue_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& e : catalogue()) out.push_back(e.first);
    return out;
  }();
  return names;
}

std::optional<ObjectKind> catalogue_kind(std::string_view name) {
  for (const auto& e : catalogue()) {
    if (e.first == name) return e.second;
  }
  return std::nullopt;
}

SceneObject make_catalogue_object(const std::string& catalogue_name, const std::string& name, const std::string& box_sizes) {
  const std::optional<ObjectKind> kind = catalogue_kind(catalogue_name);
  if (!kind) throw NotFoundError("no catalogue object '" + catalogue_name + "' (catalogue: " + join(catalogue_names()) + ")");
  SceneObject o;
  switch (*kind) {
    case ObjectKind::kTable: o = make_table(); break;
    case ObjectKind::kRack: o = make_rack(0.0, 0.0, 0.0); break;
    case ObjectKind::kHook: o = make_hook(0.0, 0.0, 0.0); break;
    case ObjectKind::kBox: o = make_box(catalogue_name, default_box_size(catalogue_name, box_sizes), 0.0, 0.0, 0.0); break;
  }
  o.name = name;
  return o;
}

// ---- specification ---------------------------------------------------------------------------------------

std::string SkeletonAction::to_string() const {
  std::string s = std::string(sim::to_string(skill)) + "(";
  for (std::size_t i = 0; i < args.size(); ++i) s += (i ? ", " : "") + args[i];
  return s + ")";
}

PrimitiveCall SkeletonAction::call(const Action& action) const { return {sim::to_string(skill), args, action}; }

bool TaskSpec::is_distribution() const {
  return variants.size() > 1 || std::any_of(objects.begin(), objects.end(), [](const ObjectSlot& s) { return !s.fixed(); });
}

const ObjectSlot* TaskSpec::find_slot(std::string_view slot_name) const {
  for (const ObjectSlot& s : objects) {
    if (s.name == slot_name) return &s;
  }
  return nullptr;
}

const ObjectGroup* TaskSpec::find_group(std::string_view group_name) const {
  for (const ObjectGroup& g : groups) {
    if (g.name == group_name) return &g;
  }
  return nullptr;
}

TaskSpec parse_task_spec(const std::string& yaml_text, const std::string& source) {
  const Reporter r(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    r.fail(e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) r.fail(root, "", "a task file must be a mapping, got " + describe(root));
  r.only_keys(root, "", {"name", "description", "objects", "groups", "skeleton", "initial_state", "variants"});

  TaskSpec spec;
  spec.source = source;
  if (!root["name"].IsDefined()) r.fail(0, "", "missing 'name'");
  spec.name = r.scalar(root["name"], "name");
  if (!is_identifier(spec.name)) r.fail(root["name"], "name", "'" + spec.name + "' is not an identifier [A-Za-z0-9_]");
  if (root["description"].IsDefined()) spec.description = r.scalar(root["description"], "description");

  spec.groups = parse_groups(r, root["groups"]);
  const YAML::Node objects = root["objects"];
  if (!objects.IsDefined()) r.fail(0, "", "missing 'objects'");
  if (!objects.IsSequence() || objects.size() == 0) r.fail(objects, "objects", "expected a non-empty list");
  for (std::size_t i = 0; i < objects.size(); ++i) spec.objects.push_back(parse_slot(r, objects[i], i, spec.groups));
  validate_objects(r, spec, objects);
  for (const ObjectGroup& g : spec.groups) {
    if (std::none_of(spec.objects.begin(), spec.objects.end(), [&](const ObjectSlot& s) { return s.group == g.name; })) {
      r.fail(g.line, "groups." + g.name, "no object slot uses this group");
    }
  }

  const YAML::Node variants = root["variants"];
  const bool top_level = root["skeleton"].IsDefined() || root["initial_state"].IsDefined();
  if (variants.IsDefined() && top_level) {
    r.fail(variants, "variants", "give either 'variants' or a top-level 'skeleton'/'initial_state', not both");
  }
  std::vector<YAML::Node> bodies;
  if (variants.IsDefined()) {
    if (!variants.IsSequence() || variants.size() == 0) r.fail(variants, "variants", "expected a non-empty list");
    for (std::size_t i = 0; i < variants.size(); ++i) bodies.push_back(variants[i]);
  } else {
    bodies.push_back(root);
  }
  int with_probability = 0;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const YAML::Node body = bodies[i];
    const std::string prefix = variants.IsDefined() ? "variants[" + std::to_string(i) + "]." : "";
    TaskVariant v;
    v.line = Reporter::line_of(body);
    if (variants.IsDefined()) {
      if (!body.IsMap()) r.fail(body, "variants[" + std::to_string(i) + "]", "expected a mapping, got " + describe(body));
      r.only_keys(body, "variants[" + std::to_string(i) + "]", {"probability", "skeleton", "initial_state", "description"});
      if (body["description"].IsDefined()) v.description = r.scalar(body["description"], prefix + "description");
      if (body["probability"].IsDefined()) {
        ++with_probability;
        try {
          v.probability = body["probability"].as<double>();
        } catch (const YAML::Exception&) {
          r.fail(body["probability"], prefix + "probability", "expected a number, got " + describe(body["probability"]));
        }
        if (!(v.probability > 0.0) || !std::isfinite(v.probability)) {
          r.fail(body["probability"], prefix + "probability", "must be a positive number");
        }
      }
    }
    if (!body["skeleton"].IsDefined()) r.fail(body, prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1), "missing 'skeleton'");
    v.skeleton = parse_skeleton(r, body["skeleton"], prefix, spec);
    std::vector<int> lines;
    v.initial_state = parse_state(r, body["initial_state"], prefix, spec, &lines);
    check_consistency(r, spec, v, lines, prefix);
    spec.variants.push_back(std::move(v));
  }
  if (with_probability != 0 && with_probability != static_cast<int>(spec.variants.size())) {
    r.fail(variants, "variants", "give a probability for every variant or for none");
  }
  double total = 0.0;
  for (const TaskVariant& v : spec.variants) total += v.probability;
  for (TaskVariant& v : spec.variants) v.probability /= total;
  return spec;
}

TaskSpec load_task_spec(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw NotFoundError("cannot read task file '" + file.string() + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parse_task_spec(text.str(), file.string());
}

// ---- finding task files ------------------------------------------------------------------------------------

std::filesystem::path source_tasks_dir() {
#ifdef STAP_SIM_SOURCE_TASKS_DIR
  return fs::path(STAP_SIM_SOURCE_TASKS_DIR);
#else
  // This file is <repo>/src/stap_sim/src/task_spec.cpp, which CMake compiles by its absolute path.
  return fs::path(__FILE__).parent_path().parent_path().parent_path().parent_path() / "config" / "tasks";
#endif
}

std::filesystem::path installed_tasks_dir() {
  return installed_data_directory(reinterpret_cast<const void*>(&installed_tasks_dir), "stap_sim", "tasks");
}

std::filesystem::path resolve_tasks_dir(const std::filesystem::path& explicit_dir, const std::filesystem::path& fallback) {
  return resolve_data_directory(explicit_dir, {"tasks", "STAP_TASKS_DIR", installed_tasks_dir(), fallback});
}

std::vector<std::string> list_tasks(const std::filesystem::path& dir) { return yaml_file_stems(resolve_tasks_dir(dir)); }

TaskSpec load_task(const std::string& name, const std::filesystem::path& dir) {
  std::error_code ec;
  const fs::path as_path(name);
  if (as_path.extension() == ".yaml" && fs::is_regular_file(as_path, ec)) return load_task_spec(as_path);
  const fs::path root = resolve_tasks_dir(dir);
  const fs::path file = root / (name + ".yaml");
  if (!is_identifier(name) || !fs::is_regular_file(file, ec)) {
    throw NotFoundError("no task '" + name + "' in '" + root.string() + "' (available: " + join(list_tasks(root)) + ")");
  }
  TaskSpec spec = load_task_spec(file);
  if (spec.name != name) {
    throw TaskSpecError(file.string() + ": name '" + spec.name + "' does not match the file name '" + name + ".yaml'");
  }
  return spec;
}

}  // namespace stap::sim
