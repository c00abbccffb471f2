#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/rtps/common/Locator.h>

namespace pf::dds::detail {

// Locators found in one SPDP participant announcement (DATA(p)), as sent on the wire.
struct SpdpLocators {
    std::vector<eprosima::fastrtps::rtps::Locator_t> metatraffic_unicast;
    std::vector<eprosima::fastrtps::rtps::Locator_t> metatraffic_multicast;
    std::vector<eprosima::fastrtps::rtps::Locator_t> default_unicast;
    std::vector<eprosima::fastrtps::rtps::Locator_t> default_multicast;
};

using GuidPrefix = std::array<std::uint8_t, 12>;

// Parses one RTPS datagram; returns the locators if it carries an SPDP announcement of
// `participant`. Malformed input yields nullopt, never a crash.
std::optional<SpdpLocators> parse_spdp_locators(const std::uint8_t* data, std::size_t size,
                                                const GuidPrefix& participant);

// Binds a free SPDP unicast port of `domain` on 127.0.0.1 (one a participant id 0..31 would
// use, so initial-peer announcements reach it) and returns the first announcement of
// `participant` received within `timeout`. Throws DdsError on socket failure or timeout.
SpdpLocators capture_spdp_locators(std::uint32_t domain, const GuidPrefix& participant,
                                   std::chrono::milliseconds timeout);

}  // namespace pf::dds::detail
