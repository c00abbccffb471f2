#include "dds/security_setup.hpp"

#include <cstdlib>
#include <filesystem>

#include "dds/error.hpp"

namespace pf::dds {
namespace {

std::string existing(const std::filesystem::path& p, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) {
    throw DdsError("security: " + what + " " + p.string() +
                   ": no such file (tools/security init DIR builds it)");
  }
  return std::filesystem::absolute(p).lexically_normal().string();
}

}  // namespace

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  const std::filesystem::path root(dir);
  const auto id = root / "identities" / identity;
  SecurityFiles f;
  f.identity = identity;
  f.ca = existing(root / "ca.pem", "CA certificate");
  f.governance = existing(root / "governance.p7s", "governance");
  f.certificate = existing(id / "cert.pem", "identity certificate of '" + identity + "'");
  f.private_key = existing(id / "key.pem", "private key of '" + identity + "'");
  f.permissions = existing(id / "permissions.p7s", "permissions of '" + identity + "'");
  return f;
}

std::optional<SecurityFiles> security_files_from_env(const std::string& participant_name) {
  const char* dir = std::getenv("PF_DDS_SECURITY");
  if (dir == nullptr || *dir == '\0') return std::nullopt;
  const char* identity = std::getenv("PF_DDS_IDENTITY");
  return security_files(dir, identity != nullptr && *identity != '\0' ? identity : participant_name);
}

void apply_security(const SecurityFiles& f, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& p = qos.properties().properties();
  const auto set = [&p](const std::string& name, const std::string& value) { p.emplace_back(name, value); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.ca);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.ca);
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace pf::dds
