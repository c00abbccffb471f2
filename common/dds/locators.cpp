#include "dds/locators.hpp"

#include <fastrtps/utils/IPLocator.h>

namespace pf::dds {

std::string locator_to_string(const eprosima::fastrtps::rtps::Locator_t& locator) {
    using eprosima::fastrtps::rtps::IPLocator;
    const std::string port = std::to_string(locator.port);
    switch (locator.kind) {
        case LOCATOR_KIND_UDPv4:
            return "UDPv4:" + IPLocator::toIPv4string(locator) + ":" + port;
        case LOCATOR_KIND_TCPv4:
            return "TCPv4:" + IPLocator::toIPv4string(locator) + ":" + port;
        case LOCATOR_KIND_UDPv6:
            return "UDPv6:[" + IPLocator::toIPv6string(locator) + "]:" + port;
        case LOCATOR_KIND_TCPv6:
            return "TCPv6:[" + IPLocator::toIPv6string(locator) + "]:" + port;
        case LOCATOR_KIND_SHM:
            return "SHM:" + port;
        default:
            return "kind-" + std::to_string(locator.kind) + ":" + port;
    }
}

std::vector<std::string> locator_strings(const eprosima::fastrtps::rtps::RemoteLocatorList& list) {
    std::vector<std::string> out;
    for (const auto& locator : list.unicast) out.push_back(locator_to_string(locator));
    for (const auto& locator : list.multicast) out.push_back(locator_to_string(locator));
    return out;
}

}  // namespace pf::dds
