#include "dds/rtps_screen.hpp"

namespace pf::dds {
namespace {

constexpr std::size_t kHeaderSize = 20;  // "RTPS", version, vendor id, GUID prefix
constexpr std::size_t kSubmessageHeaderSize = 4;
constexpr uint8_t kPad = 0x01;
constexpr uint8_t kInfoTimestamp = 0x09;

RtpsScreenResult drop(const char* reason) { return {0, reason, false}; }

}  // namespace

RtpsScreenResult screen_rtps(const uint8_t* data, std::size_t size) {
  if (size < kHeaderSize) return drop("shorter than an RTPS header");
  if (data[0] != 'R' || data[1] != 'T' || data[2] != 'P' || data[3] != 'S') return drop("no RTPS magic");
  if (data[4] != 2) return drop("not RTPS version 2");
  std::size_t pos = kHeaderSize;
  if (pos == size) return drop("no submessage");
  while (pos < size) {
    if (size - pos < kSubmessageHeaderSize) return drop("a truncated submessage header");
    const uint8_t id = data[pos];
    const bool little_endian = (data[pos + 1] & 0x01) != 0;
    const std::size_t length =
        little_endian ? (data[pos + 2] | (data[pos + 3] << 8)) : ((data[pos + 2] << 8) | data[pos + 3]);
    if (id == kStatisticsSubmessageId) {
      if (pos == kHeaderSize) return drop("only a statistics submessage");
      return {pos, nullptr, true};
    }
    const std::size_t body_start = pos + kSubmessageHeaderSize;
    // Length 0 means "up to the end of the message", except for the two submessages that may be
    // empty (8.3.3.2.3).
    if (length == 0 && id != kPad && id != kInfoTimestamp) return {size, nullptr, false};
    if (length > size - body_start) return drop("a submessage longer than the datagram");
    // Submessages start on 4-byte boundaries: the next header is where Fast DDS will look for it.
    pos = body_start + ((length + 3) & ~std::size_t{3});
  }
  return {size, nullptr, false};
}

}  // namespace pf::dds
