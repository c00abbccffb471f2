#pragma once
// One recorded sample of a channel as this build's type, judged by how the channel's recorded
// type compares with this build's (RecordedChannel::appended_since).
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "bag_play/recorded_channels.hpp"
#include "logger/recorded_decode.hpp"

namespace pf::bag {

// Throws std::runtime_error starting with `where`: before decoding when the type changed other
// than by members at its end (its bytes could decode and mean something else), and when the
// bytes do not decode.
template <class PubSubType>
typename PubSubType::type decode_channel_sample(std::span<const std::uint8_t> bytes,
                                                const RecordedChannel& channel, const std::string& where) {
  if (!channel.appended_since) {
    throw std::runtime_error(where + ": the recording was made with an IDL other than this build's (" +
                             channel.type_change() +
                             "); replay it with the version of passiflight that made it");
  }
  PubSubType type;
  typename PubSubType::type sample;
  if (!logger::decode_recorded(bytes, channel.decodes_with_appended_members(), type, sample)) {
    throw std::runtime_error(where + ": CDR bytes do not decode as " + type.getName() +
                             (channel.same_type_as_this_build()
                                  ? std::string()
                                  : " (the recording was made with an IDL other than this build's: " +
                                        channel.type_change() + ")"));
  }
  return sample;
}

}  // namespace pf::bag
