#pragma once

#include <string>
#include <vector>

#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/common/RemoteLocators.hpp>

namespace pf::dds {

// "UDPv4:127.0.0.1:7412", "UDPv6:[::1]:7412", "TCPv4:127.0.0.1:5100", "SHM:7413",
// "kind-<n>:<port>" for anything else.
std::string locator_to_string(const eprosima::fastrtps::rtps::Locator_t& locator);

// Unicast and multicast locators of one list, unicast first.
std::vector<std::string> locator_strings(const eprosima::fastrtps::rtps::RemoteLocatorList& list);

}  // namespace pf::dds
