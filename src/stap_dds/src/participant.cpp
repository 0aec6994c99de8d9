#include "stap_dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "stap_dds/checked_type_support.hpp"
#include "stap_dds/errors.hpp"
#include "stap_dds/security.hpp"

namespace stap::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value ? value : "";
}

bool file_exists(const std::string& path) { return std::ifstream(path).good(); }

std::string default_profiles_file() {
  // Installed location first, then the source tree (for tests run from a build directory).
  for (const char* candidate : {STAP_DDS_INSTALLED_PROFILES_FILE, STAP_DDS_SOURCE_PROFILES_FILE}) {
    if (file_exists(candidate)) return candidate;
  }
  throw DdsError(std::string("the STAP loopback profile is missing (looked for ") +
                 STAP_DDS_INSTALLED_PROFILES_FILE + "); refusing to fall back to Fast DDS's default transports");
}

}  // namespace

int domain_id_from_environment() {
  const std::string text = environment("STAP_DOMAIN_ID");
  if (text.empty()) return 0;
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (*end != '\0' || value < 0 || value > 232) {
    throw DdsError("STAP_DOMAIN_ID='" + text + "' is not a domain id (an integer from 0 to 232)");
  }
  return static_cast<int>(value);
}

std::pair<std::string, std::string> resolve_profile(const ParticipantOptions& options) {
  std::string file = options.profiles_file;
  std::string profile = options.profile;
  if (file.empty()) file = environment("STAP_DDS_PROFILES_FILE");
  if (profile.empty()) profile = environment("STAP_DDS_PROFILE");
  if (file.empty()) file = default_profiles_file();
  if (profile.empty()) profile = "stap_loopback";
  return {file, profile};
}

Participant::Participant(const ParticipantOptions& options) : name_(options.name) {
  domain_id_ = options.domain_id >= 0 ? options.domain_id : domain_id_from_environment();
  const auto [file, profile] = resolve_profile(options);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (!file_exists(file)) throw DdsError("DDS profiles file '" + file + "' does not exist");
  // Loading the same file again is harmless; Fast DDS keeps the first definition of each profile.
  factory->load_XML_profiles_file(file);
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS profile '" + profile + "' not found in '" + file + "'");
  }
  qos.name(name_);
  std::string keystore = options.security_directory.empty() ? environment("STAP_DDS_SECURITY")
                                                              : options.security_directory;
  if (!keystore.empty()) {
    std::string identity = options.identity.empty() ? environment("STAP_DDS_IDENTITY") : options.identity;
    if (identity.empty()) identity = name_;
    enable_security(qos, security_files(keystore, identity));
  }
  // The listener is for discovery only: with DATA_ON_READERS enabled on it, DDS would route every sample there
  // instead of to the readers' own listeners.
  participant_ = factory->create_participant(domain_id_, qos, options.listener,
                                             fdds::StatusMask::all() >> fdds::StatusMask::data_on_readers());
  if (participant_ == nullptr) {
    throw DdsError("could not create a DDS participant on domain " + std::to_string(domain_id_) +
                   " with profile '" + profile + "'");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw DdsError("could not create the publisher/subscriber of participant '" + name_ + "'");
  }
}

Participant::~Participant() {
  // Readers and writers belong to their owners, which must be destroyed first; delete what is left.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::string Participant::guid_prefix() const {
  std::ostringstream out;
  const auto& prefix = participant_->guid().guidPrefix;
  for (auto byte : prefix.value) out << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(byte);
  return out.str();
}

fdds::Topic* Participant::topic(const std::string& topic_name, fdds::TypeSupport type) {
  type = checked(std::move(type));  // a malformed sample is dropped, never thrown into the reader's thread
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = topics_.find(topic_name);
  if (found != topics_.end()) {
    if (found->second->get_type_name() != type.get_type_name()) {
      throw DdsError("topic '" + topic_name + "' already has type " + found->second->get_type_name() +
                     ", not " + type.get_type_name());
    }
    return found->second;
  }
  if (participant_->find_type(type.get_type_name()).empty()) type.register_type(participant_);
  fdds::Topic* created = participant_->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) throw DdsError("could not create topic '" + topic_name + "'");
  topics_.emplace(topic_name, created);
  return created;
}

}  // namespace stap::dds
