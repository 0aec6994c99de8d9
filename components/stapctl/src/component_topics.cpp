#include "component_topics.hpp"

#include <dlfcn.h>
#include <yaml-cpp/yaml.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <memory>
#include <stdexcept>

#include "stap_dds/component_registry.hpp"
#include "stap_dds/names.hpp"

namespace stapctl {

namespace {

namespace fdds = eprosima::fastdds::dds;

const stap::dds::ComponentTypeInfo& component_type(const std::string& type) {
  if (const auto* info = stap::dds::find_component_type(type)) return *info;
  const auto colons = type.find("::");
  if (colons == std::string::npos || colons == 0) {
    throw std::invalid_argument("component type '" + type + "' is not of the form package::Class");
  }
  const std::string library = "lib" + type.substr(0, colons) + "_components.so";
  if (dlopen(library.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
    throw std::invalid_argument("component type '" + type + "': cannot load " + library + ": " + dlerror());
  }
  if (const auto* info = stap::dds::find_component_type(type)) return *info;
  throw std::invalid_argument(library + " defines no component type '" + type + "'");
}

// The topics of a service a component calls, from the value of one of its *_service parameters.
void add_called(const std::string& target, ComponentTopics& out) {
  if (target.empty()) return;
  if (target.find('/') != std::string::npos) {
    out.publish.insert(stap::dds::request_topic_name(target));
    out.subscribe.insert(stap::dds::reply_topic_name(target));
    return;
  }
  out.publish.insert("rq/stap/" + target + "/*");
  out.subscribe.insert("rr/stap/" + target + "/*");
  out.subscribe.insert("rt/stap/" + target + "/*");
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

ComponentTopics component_topics(const std::vector<std::string>& specs, const std::string& parameter_file,
                                 int domain_id) {
  stap::dds::ParticipantOptions participant_options;
  participant_options.name = "stapctl_topics";
  participant_options.domain_id = domain_id;
  auto participant = std::make_shared<stap::dds::Participant>(participant_options);
  std::vector<std::unique_ptr<stap::dds::Component>> components;
  ComponentTopics out;
  for (const std::string& spec : specs) {
    const auto equals = spec.find('=');
    const auto& info = component_type(spec.substr(0, equals));
    stap::dds::ComponentOptions options;
    options.name = equals == std::string::npos ? info.default_name : spec.substr(equals + 1);
    options.parameter_file = parameter_file;
    options.participant = participant;
    components.push_back(info.factory(options));
    stap::dds::Component& component = *components.back();
    const auto configured = component.change_state(stap::msg::TRANSITION_CONFIGURE);
    if (!configured.success) {
      throw std::runtime_error("component '" + component.name() + "' (" + info.type +
                               ") failed to configure: " + configured.message);
    }
    for (const auto& field : component.describe_parameters()) {
      if (ends_with(field.key, "_service")) add_called(YAML::Load(field.value).as<std::string>(""), out);
    }
  }
  std::vector<fdds::DataWriter*> writers;
  participant->publisher()->get_datawriters(writers);
  for (const auto* w : writers) out.publish.insert(w->get_topic()->get_name());
  std::vector<fdds::DataReader*> readers;
  participant->subscriber()->get_datareaders(readers);
  for (const auto* r : readers) out.subscribe.insert(r->get_topicdescription()->get_name());
  for (auto& c : components) c->shut_down();
  return out;
}

}  // namespace stapctl
