#pragma once

#include <stdexcept>
#include <string>

namespace stap_interfaces {

/// A YAML document does not fit a STAP message type. `path()` is the dotted key ("call.action[2]").
class YamlCodecError : public std::invalid_argument {
 public:
  YamlCodecError(std::string path, const std::string& reason)
      : std::invalid_argument(path.empty() ? reason : "'" + path + "': " + reason), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace stap_interfaces
