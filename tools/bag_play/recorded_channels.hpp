#pragma once
// The channels of an MCAP recording as DDS topics: topic name, DDS type name (the schema name)
// and CDR payloads, with every precondition of a replay checked once, up front.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mcap/reader.hpp"

namespace pf::bag {

struct RecordedChannel {
  std::uint16_t id = 0;
  std::string topic;
  std::string type_name;
  // This build's type against the recorded one (logger::members_appended_since): the members
  // it has gained at its end since (empty: the same type), or nullopt where it differs otherwise.
  std::optional<std::vector<std::string>> appended_since = std::vector<std::string>{};

  bool same_type_as_this_build() const { return appended_since && appended_since->empty(); }
  bool decodes_with_appended_members() const { return appended_since && !appended_since->empty(); }
  // For a message that names what differs: "pf::msg::LockstepAck differs from this build's" or
  // "... has gained promised_frames, frame_period_ns since".
  std::string type_change() const;
};

// Opens `file`; any failure is rethrown as std::runtime_error starting with the file name.
void open_recording(pf::mcap::Reader& reader, const std::filesystem::path& file);

// Throws std::runtime_error naming the file and channel when a channel is not "cdr" or has no
// schema, or when its schema names no passiflight type.
std::map<std::uint16_t, RecordedChannel> recorded_channels(const std::filesystem::path& file,
                                                           const pf::mcap::Summary& summary);

// Overwrites the vehicle_id (first member of every passiflight type) in CDR bytes with
// encapsulation header. Throws std::runtime_error when the bytes are too short.
void rewrite_vehicle_id(std::span<std::uint8_t> cdr, std::uint32_t vehicle);

}  // namespace pf::bag
