#pragma once
// A structural check of an RTPS datagram before Fast DDS parses it (RTPS 2.x, 8.3.3 and 9.4.1):
// the header, and every submessage header with a length that fits the datagram. Debian's Fast DDS
// 2.9 is built with assertions on, and some received bytes reach an assert(): one datagram with a
// short statistics submessage aborted pf-plant (RTPSStatisticsMessages.hpp:128). Fast DDS itself
// copes with the rest of what this rejects, but warns about each datagram; here it is counted.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace pf::dds {

// Fast DDS's vendor submessage carrying network statistics, appended as the last submessage of
// every datagram it sends. passiflight uses no statistics topic, so it is cut off unread.
inline constexpr uint8_t kStatisticsSubmessageId = 0x80;

struct RtpsScreenResult {
  // Bytes to hand on to Fast DDS (a prefix of the datagram); 0: drop the datagram.
  std::size_t forward_size = 0;
  // Why it was dropped (static text), or nullptr when forwarded.
  const char* reason = nullptr;
  bool statistics_cut = false;
};

RtpsScreenResult screen_rtps(const uint8_t* data, std::size_t size);

}  // namespace pf::dds
