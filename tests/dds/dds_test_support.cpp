#include "dds_test_support.hpp"

#include <cctype>
#include <filesystem>
#include <system_error>

namespace pf::dds::test {
namespace {

std::set<std::string> shm_entries() {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", ec)) {
    names.insert(entry.path().filename().string());
  }
  return names;
}

// RTPS ports of one domain: 7400 + 250 * domain + [0, 250). Fast DDS names its SHM port files
// "fastrtps_port<port>..." (and "sem.fastrtps_port<port>..."), so a name carries its domain.
bool belongs_to_domain(const std::string& name, std::uint32_t domain) {
  for (const std::string prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
    if (name.rfind(prefix, 0) != 0) continue;
    std::size_t digits = prefix.size();
    while (digits < name.size() && std::isdigit(static_cast<unsigned char>(name[digits]))) ++digits;
    if (digits == prefix.size()) return false;
    const unsigned long port = std::stoul(name.substr(prefix.size(), digits - prefix.size()));
    const unsigned long first = 7400 + 250ul * domain;
    return port >= first && port < first + 250;
  }
  return false;
}

std::set<std::uint32_t>& claimed_in_this_process() {
  static std::set<std::uint32_t> claimed;
  return claimed;
}

}  // namespace

std::uint32_t DdsTest::claim_domain(std::uint32_t domain) {
  // 100..119, then 129 and 138 once those ran out; other suites own the domains in between.
  EXPECT_TRUE((domain >= 100u && domain <= 119u) || domain == 129u || domain == 138u) << "domain " << domain;
  EXPECT_TRUE(claimed_in_this_process().insert(domain).second)
      << "domain " << domain << " is used by two tests";
  if (domains_.empty()) shm_before_ = shm_entries();
  domains_.push_back(domain);
  return domain;
}

void DdsTest::TearDown() {
  // Participants of the test body are gone by now. Remove only SHM files that appeared during
  // this test AND belong to one of its domains: nothing another test or process owns.
  for (const auto& name : shm_entries()) {
    if (shm_before_.count(name) != 0) continue;
    for (std::uint32_t domain : domains_) {
      if (belongs_to_domain(name, domain)) {
        std::error_code ec;
        std::filesystem::remove(std::filesystem::path("/dev/shm") / name, ec);
        break;
      }
    }
  }
}

bool is_loopback_or_shm(const std::string& locator) {
  return locator.rfind("UDPv4:127.0.0.1:", 0) == 0 || locator.rfind("SHM:", 0) == 0;
}

}  // namespace pf::dds::test
