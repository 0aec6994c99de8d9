#pragma once

/// Configuration as plain structs with defaults, visited by name (the Drake pattern).
///
/// A config struct lists its fields once:
///
///     struct SolverConfig {
///       double time_step = 1.0 / 240;
///       int iterations = 20;
///       std::string space = "quadtree";
///       template <class Archive> void serialize(Archive& a) {
///         a.field("time_step", time_step, "physics step [s]", stap::config::Range{1e-4, 0.05});
///         a.field("iterations", iterations, "QuickStep iterations", stap::config::Range{1, 500});
///         a.field("space", space, "collision space", stap::config::Choices{"quadtree", "simple", "hash"});
///       }
///     };
///
/// and gets, from that one list: YAML loading that names the bad key and why (`load_config`), YAML writing
/// (`to_yaml`), per-key documentation (`describe_config`) and validation of a single changed key (`set_config_key`).
/// Nested structs with their own `serialize`, `std::vector<T>` and `std::array<T, N>` fields work as well.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "stap_core/errors.hpp"

namespace stap::config {

/// Inclusive numeric bounds for a field. Either side may be left open.
struct Range {
  std::optional<double> min;
  std::optional<double> max;
  Range() = default;
  Range(double lo, double hi) : min(lo), max(hi) {}
  static Range at_least(double lo) { Range r; r.min = lo; return r; }
  std::string to_string() const;
};

/// The allowed values of a string field.
struct Choices {
  std::vector<std::string> values;
  Choices(std::initializer_list<std::string> v) : values(v) {}
  std::string to_string() const;
};

/// Optional constraints and documentation attached to a field.
struct FieldSpec {
  std::string doc;
  std::optional<Range> range;
  std::optional<Choices> choices;
};

namespace detail {

template <class T, class = void>
struct has_serialize : std::false_type {};
template <class T>
struct has_serialize<T, std::void_t<decltype(std::declval<T&>().serialize(std::declval<int&>()))>>
    : std::true_type {};

// A struct is "visitable" when it has a templated serialize(Archive&); probing with int& is enough for SFINAE
// because the body is not instantiated.
template <class T>
constexpr bool is_struct_v = has_serialize<T>::value;

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};

template <class T>
struct is_array : std::false_type {};
template <class T, std::size_t N>
struct is_array<std::array<T, N>> : std::true_type {};

std::string join_path(const std::string& prefix, const std::string& name);
std::string describe_node(const YAML::Node& node);
void check_range(const std::string& path, double value, const FieldSpec& spec);
void check_choice(const std::string& path, const std::string& value, const FieldSpec& spec);

template <class T>
const char* type_name() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (is_vector<T>::value || is_array<T>::value) return "a list";
  else return "a mapping";
}

}  // namespace detail

class YamlReader;

/// Reads `node` into `out`, field by field. Keys missing from `node` keep their current (default) values.
/// @throws ConfigError naming the dotted key path when a key is unknown, a value has the wrong type, is not
///         finite, is out of its Range or not among its Choices.
template <class T>
void load_config(const YAML::Node& node, T& out, const std::string& path = "");

/// Writes every field of `value` to a YAML mapping.
template <class T>
YAML::Node to_yaml(const T& value);

/// Reads a YAML value of a single field type (used by the reader and by set_config_key).
template <class T>
void read_value(const YAML::Node& node, T& out, const std::string& path, const FieldSpec& spec);

/// The three ways a serialize() lists a field (plain, with a Range, with Choices), forwarded to the visitor's
/// `visit(name, value, spec)`.
template <class Visitor>
class FieldOverloads {
 public:
  template <class T>
  void field(const char* name, T& value, std::string doc = {}) {
    self().visit(name, value, FieldSpec{std::move(doc), std::nullopt, std::nullopt});
  }
  template <class T>
  void field(const char* name, T& value, std::string doc, Range range) {
    self().visit(name, value, FieldSpec{std::move(doc), range, std::nullopt});
  }
  template <class T>
  void field(const char* name, T& value, std::string doc, Choices choices) {
    self().visit(name, value, FieldSpec{std::move(doc), std::nullopt, std::move(choices)});
  }

 private:
  Visitor& self() { return static_cast<Visitor&>(*this); }
};

class YamlReader : public FieldOverloads<YamlReader> {
 public:
  YamlReader(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) {
      throw ConfigError(path_, "expected a mapping, got " + detail::describe_node(node_));
    }
  }

  /// Throws for the first key in the node that no field claimed.
  void reject_unknown_keys() const;

  template <class T>
  void visit(const char* name, T& value, const FieldSpec& spec) {
    known_.insert(name);
    if (!node_ || node_.IsNull()) return;
    const YAML::Node child = node_[name];
    if (!child.IsDefined()) return;
    read_value(child, value, detail::join_path(path_, name), spec);
  }

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> known_;
};

class YamlWriter {
 public:
  YamlWriter() : node_(YAML::NodeType::Map) {}

  template <class T, class... Spec>
  void field(const char* name, const T& value, Spec&&...) {
    node_[name] = encode(value);
  }

  YAML::Node node() const { return node_; }

  template <class T>
  static YAML::Node encode(const T& value) {
    if constexpr (detail::is_struct_v<T>) {
      return to_yaml(value);
    } else if constexpr (detail::is_vector<T>::value || detail::is_array<T>::value) {
      YAML::Node list(YAML::NodeType::Sequence);
      for (const auto& item : value) list.push_back(encode(item));
      return list;
    } else {
      return YAML::Node(value);
    }
  }

 private:
  YAML::Node node_;
};

/// One field's description: dotted key, type, default (current) value as YAML, doc, constraint.
struct FieldDescription {
  std::string key;
  std::string type;
  std::string value;
  std::string doc;
  std::string constraint;
};

class DescribingVisitor : public FieldOverloads<DescribingVisitor> {
 public:
  explicit DescribingVisitor(std::string prefix) : prefix_(std::move(prefix)) {}

  std::vector<FieldDescription> fields;

  template <class T>
  void visit(const char* name, T& value, const FieldSpec& spec) {
    const std::string key = detail::join_path(prefix_, name);
    if constexpr (detail::is_struct_v<T>) {
      DescribingVisitor nested(key);
      value.serialize(nested);
      fields.insert(fields.end(), nested.fields.begin(), nested.fields.end());
    } else {
      YAML::Emitter out;
      out << YAML::Flow << YamlWriter::encode(value);
      std::string constraint;
      if (spec.range) constraint = spec.range->to_string();
      if (spec.choices) constraint = spec.choices->to_string();
      fields.push_back({key, detail::type_name<T>(), out.c_str(), spec.doc, constraint});
    }
  }

 private:
  std::string prefix_;
};

/// Lists every leaf field of a config struct with its current value.
template <class T>
std::vector<FieldDescription> describe_config(const T& value) {
  T copy = value;
  DescribingVisitor visitor("");
  copy.serialize(visitor);
  return visitor.fields;
}

/// Sets one dotted key ("solver.time_step") of a copy of `config` from a YAML value, validating it exactly as a
/// file would be; returns the updated copy, `config` is untouched when this throws.
/// @throws ConfigError for an unknown key, a wrong type or a value outside its constraint.
template <class T>
T set_config_key(const T& config, const std::string& dotted_key, const YAML::Node& value) {
  std::stringstream parts(dotted_key);
  std::string part;
  std::vector<std::string> names;
  while (std::getline(parts, part, '.')) names.push_back(part);
  if (names.empty()) throw ConfigError(dotted_key, "empty parameter name");
  // Build {a: {b: value}} for "a.b".
  YAML::Node leaf = value;
  for (auto it = names.rbegin(); it != names.rend(); ++it) {
    YAML::Node wrap(YAML::NodeType::Map);
    wrap[*it] = leaf;
    leaf = wrap;
  }
  T updated = config;
  load_config(leaf, updated);
  return updated;
}

/// Reads the YAML value at `dotted_key` of a config struct.
/// @throws ConfigError when there is no such key.
template <class T>
YAML::Node get_config_key(const T& config, const std::string& dotted_key) {
  YAML::Node node = YAML::Clone(to_yaml(config));
  std::stringstream parts(dotted_key);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node.IsMap() || !node[part].IsDefined()) throw ConfigError(dotted_key, "no such parameter");
    node = node[part];
  }
  return node;
}

// ---- template definitions ------------------------------------------------------------------------------------

template <class T>
void read_value(const YAML::Node& node, T& out, const std::string& path, const FieldSpec& spec) {
  if constexpr (detail::is_struct_v<T>) {
    load_config(node, out, path);
  } else if constexpr (detail::is_vector<T>::value) {
    if (!node.IsSequence()) throw ConfigError(path, "expected a list, got " + detail::describe_node(node));
    T values;
    values.resize(node.size());
    for (std::size_t i = 0; i < node.size(); ++i) {
      read_value(node[i], values[i], path + "[" + std::to_string(i) + "]", spec);
    }
    out = std::move(values);
  } else if constexpr (detail::is_array<T>::value) {
    if (!node.IsSequence() || node.size() != out.size()) {
      throw ConfigError(path, "expected a list of " + std::to_string(out.size()) + " values, got " +
                                  detail::describe_node(node));
    }
    T values = out;
    for (std::size_t i = 0; i < node.size(); ++i) {
      read_value(node[i], values[i], path + "[" + std::to_string(i) + "]", spec);
    }
    out = values;
  } else {
    if (!node.IsScalar()) {
      throw ConfigError(path, std::string("expected ") + detail::type_name<T>() + ", got " +
                                  detail::describe_node(node));
    }
    T value{};
    if (!YAML::convert<T>::decode(node, value)) {
      throw ConfigError(path, std::string("expected ") + detail::type_name<T>() + ", got " +
                                  detail::describe_node(node));
    }
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      // yaml-cpp decodes "1.5" into an int as 1 on some paths; insist on an integer literal.
      if (node.Scalar().find_first_of(".eE") != std::string::npos) {
        throw ConfigError(path, "expected an integer, got " + detail::describe_node(node));
      }
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) throw ConfigError(path, "must be a finite number, got " + node.Scalar());
    }
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      detail::check_range(path, static_cast<double>(value), spec);
    }
    if constexpr (std::is_same_v<T, std::string>) {
      detail::check_choice(path, value, spec);
    }
    out = value;
  }
}

template <class T>
void load_config(const YAML::Node& node, T& out, const std::string& path) {
  static_assert(detail::is_struct_v<T>, "load_config needs a struct with a serialize(Archive&) member");
  T updated = out;
  YamlReader reader(node, path);
  updated.serialize(reader);
  reader.reject_unknown_keys();
  out = std::move(updated);
}

template <class T>
YAML::Node to_yaml(const T& value) {
  T copy = value;
  YamlWriter writer;
  copy.serialize(writer);
  return writer.node();
}

/// Loads a config struct from a YAML file. @throws ConfigError (file unreadable, bad YAML, bad key).
template <class T>
T load_config_file(const std::string& file, const std::string& section = "") {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw ConfigError("", file + ": " + e.what());
  }
  T out;
  const YAML::Node node = section.empty() ? root : root[section];
  load_config(node, out);
  return out;
}

}  // namespace stap::config
