#pragma once

#include <stdexcept>
#include <string>

namespace stap {

/// A caller passed a value the API cannot accept (wrong size, NaN, unknown name, out of range).
/// Components answer it with INVALID_ARGUMENT and the message.
class InvalidArgumentError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A name (object, skill, task, component) that is not known.
class NotFoundError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The call is valid but the system is not in a state to serve it (e.g. busy, not configured).
class FailedPreconditionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration value or file is wrong. `key()` is the dotted path of the offending key ("sim.time_step").
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(std::string key, const std::string& reason)
      : std::invalid_argument(key.empty() ? reason : "'" + key + "': " + reason), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

}  // namespace stap
