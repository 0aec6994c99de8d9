#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "stap_core/config.hpp"

namespace stap::dds {

/// A type-erased view of one component's parameter struct (a stap::config struct), so the component base can
/// serve get/set-parameter calls for any struct. Every write is validated exactly like a parameter file:
/// unknown keys, wrong types and out-of-range values throw stap::ConfigError naming the key, and leave the
/// parameters as they were.
class ParameterSet {
 public:
  /// Extra validation across fields; returns "" when valid, otherwise the reason.
  template <class Config>
  using Validator = std::function<std::string(const Config&)>;

  ParameterSet() = default;

  /// Binds `config` (which must outlive this set), guarded by `mutex`.
  template <class Config>
  static ParameterSet bind(Config* config, std::mutex* mutex, Validator<Config> validator = {}) {
    ParameterSet set;
    set.describe_ = [=] {
      std::lock_guard<std::mutex> lock(*mutex);
      return stap::config::describe_config(*config);
    };
    set.apply_ = [=](const std::vector<std::pair<std::string, YAML::Node>>& changes, bool whole_file) {
      std::lock_guard<std::mutex> lock(*mutex);
      Config updated = *config;
      for (const auto& [key, value] : changes) {
        if (whole_file) {
          stap::config::load_config(value, updated);
        } else {
          updated = stap::config::set_config_key(updated, key, value);
        }
      }
      if (validator) {
        const std::string reason = validator(updated);
        if (!reason.empty()) throw stap::ConfigError("", reason);
      }
      *config = std::move(updated);
    };
    return set;
  }

  bool bound() const { return static_cast<bool>(describe_); }

  /// Every parameter with its current value.
  std::vector<stap::config::FieldDescription> describe() const { return describe_(); }

  /// Sets several dotted keys at once, all or nothing. @throws stap::ConfigError naming the key.
  void set(const std::vector<std::pair<std::string, YAML::Node>>& changes) { apply_(changes, false); }

  /// Applies a whole mapping (a parameter file's section). @throws stap::ConfigError naming the key.
  void load(const YAML::Node& mapping) { apply_({{"", mapping}}, true); }

 private:
  std::function<std::vector<stap::config::FieldDescription>()> describe_;
  std::function<void(const std::vector<std::pair<std::string, YAML::Node>>&, bool)> apply_;
};

/// Reads the parameters meant for component `component_name` from a parameter file:
///
///     /**:                 # every component
///       parameters: {...}
///     echo_server:         # this one; wins over /**
///       parameters: {...}
///
/// Returns the merged `parameters` mapping (null when the file has none for it).
/// @throws stap::ConfigError when the file cannot be read or is not shaped like this.
YAML::Node read_parameter_file(const std::string& file, const std::string& component_name);

}  // namespace stap::dds
