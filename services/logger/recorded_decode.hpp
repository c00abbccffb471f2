#pragma once
// Decoding a recorded sample (CDR with its encapsulation header, as an MCAP "cdr" channel holds
// it) as this build's type, also where the type gained members at its end since the recording
// (mcap::appended_members): the recorded bytes are then followed by zeros, so those members read
// 0, FALSE or empty, which is what a sample meant before they existed.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <span>

namespace pf::logger {

// False when the bytes do not decode (fastcdr's throw on a short buffer included). With
// `with_appended_members` a sample cut short would read its missing recorded members as 0 too;
// MCAP's length-prefixed records and CRCs are what guard against that, not this.
template <class PubSubType>
bool decode_recorded(std::span<const std::uint8_t> cdr, bool with_appended_members, PubSubType& type,
                     typename PubSubType::type& out) {
  // The type's largest sample past the recorded bytes is room enough for any appended member.
  const std::size_t room = cdr.size() + (with_appended_members ? type.m_typeSize : 0);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(room));
  std::fill(payload.data, payload.data + room, std::uint8_t{0});
  std::copy(cdr.begin(), cdr.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(room);
  try {
    return type.deserialize(&payload, &out);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace pf::logger
