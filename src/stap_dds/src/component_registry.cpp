#include "stap_dds/component_registry.hpp"

#include <map>
#include <mutex>

namespace stap::dds {

namespace {
struct Registry {
  std::mutex mutex;
  std::map<std::string, ComponentTypeInfo> types;
};
Registry& registry() {
  static Registry instance;
  return instance;
}
}  // namespace

bool register_component_type(ComponentTypeInfo info) {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const std::string type = info.type;
  r.types.emplace(type, std::move(info));
  return true;
}

const ComponentTypeInfo* find_component_type(const std::string& type) {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  auto found = r.types.find(type);
  return found == r.types.end() ? nullptr : &found->second;
}

std::vector<std::string> registered_component_types() {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> types;
  for (const auto& entry : r.types) types.push_back(entry.first);
  return types;
}

}  // namespace stap::dds
