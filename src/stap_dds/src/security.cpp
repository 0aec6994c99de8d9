#include "stap_dds/security.hpp"

#include <filesystem>

#include "stap_dds/errors.hpp"

namespace stap::dds {

namespace {

std::string existing(const std::filesystem::path& path, const std::string& what) {
  if (!std::filesystem::is_regular_file(path)) {
    throw DdsError("DDS Security: " + what + " '" + path.string() +
                   "' is missing (create a keystore with launch_scripts/security.sh create-keystore DIR)");
  }
  return std::filesystem::absolute(path).string();
}

}  // namespace

SecurityFiles security_files(const std::string& directory, const std::string& identity) {
  const std::filesystem::path root(directory);
  const std::filesystem::path own = root / "identities" / identity;
  SecurityFiles files;
  files.ca_certificate = existing(root / "ca.cert.pem", "the CA certificate");
  files.governance = existing(root / "governance.p7s", "the signed governance");
  files.certificate = existing(own / "cert.pem", "the certificate of identity '" + identity + "'");
  files.private_key = existing(own / "key.pem", "the private key of identity '" + identity + "'");
  files.permissions = existing(own / "permissions.p7s", "the signed permissions of identity '" + identity + "'");
  return files;
}

void enable_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files) {
  auto& properties = qos.properties().properties();
  const auto add = [&](const std::string& name, const std::string& value) { properties.emplace_back(name, value); };
  const auto uri = [](const std::string& path) { return "file://" + path; };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.ca_certificate));
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.certificate));
  add("dds.sec.auth.builtin.PKI-DH.private_key", uri(files.private_key));
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(files.ca_certificate));
  add("dds.sec.access.builtin.Access-Permissions.governance", uri(files.governance));
  add("dds.sec.access.builtin.Access-Permissions.permissions", uri(files.permissions));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace stap::dds
