#include "stap_dds/names.hpp"

#include <cctype>

namespace stap::dds {

std::string validate_name(const std::string& name) {
  if (name.empty()) return "a name must not be empty";
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/')) {
      return "'" + name + "' contains '" + std::string(1, c) + "': only letters, digits, '_' and '/' are allowed";
    }
  }
  if (name.front() == '/' || name.back() == '/' || name.find("//") != std::string::npos) {
    return "'" + name + "' has a leading, trailing or double '/'";
  }
  return "";
}

}  // namespace stap::dds
