#pragma once
// DDS-Security for a participant (PKI-DH, Access-Permissions, AES-GCM-GMAC), from the lab's
// security directory that tools/security init builds:
//   DIR/ca.pem  DIR/governance.p7s  DIR/identities/<identity>/{cert.pem,key.pem,permissions.p7s}
// Chosen per process by PF_DDS_SECURITY=DIR (services: --security DIR); the identity is the
// participant's name (pf-controller), or PF_DDS_IDENTITY when set.
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <optional>
#include <string>

namespace pf::dds {

struct SecurityFiles {
  std::string identity;
  std::string ca, governance, certificate, private_key, permissions;  // absolute paths
};

// nullopt when PF_DDS_SECURITY is unset or empty. Throws DdsError naming the missing file.
std::optional<SecurityFiles> security_files_from_env(const std::string& participant_name);
SecurityFiles security_files(const std::string& dir, const std::string& identity);

void apply_security(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace pf::dds
