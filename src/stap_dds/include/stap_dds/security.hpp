#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <string>

namespace stap::dds {

/// The DDS Security credentials of one participant, as `launch_scripts/security.sh create-keystore` lays
/// them out: DIR/ca.cert.pem (identity and permissions CA), DIR/governance.p7s and
/// DIR/identities/<identity>/{cert.pem,key.pem,permissions.p7s}.
struct SecurityFiles {
  std::string ca_certificate;
  std::string governance;
  std::string certificate;
  std::string private_key;
  std::string permissions;
};

/// The credentials of `identity` in keystore `directory`.
/// @throws DdsError naming the first missing file (a secured participant never starts without credentials).
SecurityFiles security_files(const std::string& directory, const std::string& identity);

/// Turns on authentication (builtin.PKI-DH), access control (builtin.Access-Permissions) and encryption
/// (builtin.AES-GCM-GMAC) with these files (as file:// URIs, the only form Fast DDS 2.9 accepts).
void enable_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files);

}  // namespace stap::dds
