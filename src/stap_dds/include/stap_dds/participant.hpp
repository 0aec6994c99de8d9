#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "stap_dds/lost_servers.hpp"

namespace stap::dds {

/// Where a participant's transport settings come from. Defaults give the project's loopback profile.
struct ParticipantOptions {
  /// Participant name shown in discovery (and by stapctl).
  std::string name = "stap";
  /// DDS domain; negative means "from STAP_DOMAIN_ID, else 0".
  int domain_id = -1;
  /// XML profiles file; empty means "from STAP_DDS_PROFILES_FILE, else the installed config/dds/loopback.xml".
  std::string profiles_file;
  /// Participant profile inside that file; empty means "from STAP_DDS_PROFILE, else stap_loopback".
  std::string profile;
  /// DDS Security keystore (launch_scripts/security.sh); empty means "from STAP_DDS_SECURITY, else unsecured".
  std::string security_directory;
  /// The keystore identity to use; empty means "from STAP_DDS_IDENTITY, else the participant name".
  std::string identity;
  /// Optional listener for discovery events, installed at creation so that no early event is missed.
  eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr;
};

/// The domain id STAP_DOMAIN_ID names (0 when unset). @throws DdsError when it is not an integer in [0, 232].
int domain_id_from_environment();

/// The profiles file and profile name a participant with these options would use.
std::pair<std::string, std::string> resolve_profile(const ParticipantOptions& options);

/// One DDS domain participant with a publisher, a subscriber and a topic cache, created from an XML profile.
/// It never falls back to Fast DDS's built-in transports (which multicast out of every interface): a missing
/// profile is an error. Thread-safe; shared by the components of one process (composition).
class Participant {
 public:
  /// @throws DdsError when the profile cannot be loaded or the participant cannot be created.
  explicit Participant(const ParticipantOptions& options = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }
  const std::string& name() const { return name_; }
  /// The participant's GUID prefix as hex text: unique per process and participant.
  std::string guid_prefix() const;

  /// The topic of that name, created on first use (the type is registered once).
  /// @throws DdsError when the topic exists with another type, or cannot be created.
  eprosima::fastdds::dds::Topic* topic(const std::string& topic_name, eprosima::fastdds::dds::TypeSupport type);

  /// Registers `type` if needed and returns the topic with its default topic QoS.
  template <class PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& topic_name) {
    return topic(topic_name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
  }

  /// Services whose server died, as the service clients of this participant saw it.
  LostServers& lost_servers() { return lost_servers_; }

 private:
  std::string name_;
  int domain_id_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  LostServers lost_servers_;
};

}  // namespace stap::dds
