#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stap_dds/component.hpp"

namespace stap::dds {

using ComponentFactory = std::function<std::unique_ptr<Component>(ComponentOptions)>;

struct ComponentTypeInfo {
  std::string type;          // "package::Class", what a container is told to load
  std::string default_name;  // the component name when none is given
  ComponentFactory factory;
};

/// Adds a component type to the process-wide registry (normally through STAP_REGISTER_COMPONENT, when the
/// library that defines it is loaded). Registering a type twice keeps the first.
bool register_component_type(ComponentTypeInfo info);

/// nullptr when no loaded library registered `type`.
const ComponentTypeInfo* find_component_type(const std::string& type);

std::vector<std::string> registered_component_types();

}  // namespace stap::dds

/// Registers `Class` (constructible from ComponentOptions) as component type `type_name` ("package::Class").
/// Use once per class, at namespace scope of the .cpp that defines it.
#define STAP_REGISTER_COMPONENT(Class, type_name, default_name) \
  STAP_REGISTER_COMPONENT_IMPL(Class, type_name, default_name, __COUNTER__)
#define STAP_REGISTER_COMPONENT_IMPL(Class, type_name, default_name, id) \
  STAP_REGISTER_COMPONENT_IMPL2(Class, type_name, default_name, id)
#define STAP_REGISTER_COMPONENT_IMPL2(Class, type_name, default_name, id)                                  \
  namespace {                                                                                              \
  const bool stap_component_registered_##id = ::stap::dds::register_component_type(                        \
      {type_name, default_name,                                                                            \
       [](::stap::dds::ComponentOptions options) -> std::unique_ptr<::stap::dds::Component> {              \
         return std::make_unique<Class>(std::move(options));                                              \
       }});                                                                                                \
  }
