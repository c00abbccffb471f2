#pragma once
// px4_msgs samples to and from the bytes on the wire, with the generated types of the firmware
// line this build speaks (idl/px4/). Decoding checks the size against the release table first:
// Fast CDR reads a longer sample's prefix without complaint and throws out of a shorter one, and a
// bool byte that is not 0 or 1 (another line's layout) throws too, so a sample is decoded only when
// its size is that of the layout, and never on a DDS thread without a catch.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "dds/opaque_type.hpp"

namespace pf::px4 {

struct DecodeError {
  std::string what;  // e.g. "72-byte body, the v1.15 layout has 82"
};

// XCDR1 little-endian, as the Micro XRCE-DDS Agent writes and expects ("00 01 00 00").
inline bool is_cdr_le_header(const std::vector<uint8_t>& bytes) {
  return bytes.size() >= 4 && bytes[0] == 0x00 && bytes[1] == 0x01;
}

template <class PubSubType>
std::optional<typename PubSubType::type> decode(const dds::OpaqueSample& sample, uint32_t expected_body,
                                                const std::string& release, DecodeError* error) {
  auto fail = [&](std::string what) {
    if (error) error->what = std::move(what);
    return std::nullopt;
  };
  if (sample.bytes.size() < 4) return fail("sample shorter than its 4-byte encapsulation header");
  if (!is_cdr_le_header(sample.bytes)) {
    char header[16];
    std::snprintf(header, sizeof header, "%02x %02x", sample.bytes[0], sample.bytes[1]);
    return fail(std::string("encapsulation ") + header + ", not XCDR1 little-endian (00 01)");
  }
  const auto body = static_cast<uint32_t>(sample.bytes.size() - 4);
  const bool fits = body >= expected_body && body <= ((expected_body + 3u) & ~3u);
  if (!fits)
    return fail(std::to_string(body) + "-byte body, the " + release + " layout has " +
                std::to_string(expected_body));
  eprosima::fastrtps::rtps::SerializedPayload_t payload(4 + expected_body);
  std::memcpy(payload.data, sample.bytes.data(), 4 + expected_body);
  payload.length = 4 + expected_body;
  typename PubSubType::type out;
  PubSubType support;
  try {
    if (!support.deserialize(&payload, &out)) return fail("the generated type refused the bytes");
  } catch (const std::exception& e) {
    return fail(std::string("undecodable: ") + e.what());
  }
  return out;
}

// The exact bytes a generated writer puts on the wire: header + body (for golden tests).
template <class PubSubType>
std::vector<uint8_t> encode(const typename PubSubType::type& message) {
  PubSubType support;
  auto copy = message;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&copy)() + 8);
  if (!support.serialize(&copy, &payload)) return {};
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

}  // namespace pf::px4
