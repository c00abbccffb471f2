#include "bag_play/recorded_channels.hpp"

#include <stdexcept>

#include "dds/topic_types.hpp"
#include "logger/mcap_sink.hpp"

namespace pf::bag {

void open_recording(pf::mcap::Reader& reader, const std::filesystem::path& file) {
  try {
    reader.open(file);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

std::map<std::uint16_t, RecordedChannel> recorded_channels(const std::filesystem::path& file,
                                                           const pf::mcap::Summary& summary) {
  std::map<std::uint16_t, RecordedChannel> out;
  for (const auto& [id, channel] : summary.channels) {
    const std::string where = file.string() + ": channel " + std::to_string(id) + " (" + channel.topic + ")";
    if (channel.message_encoding != "cdr") {
      throw std::runtime_error(where + ": message encoding '" + channel.message_encoding +
                               "', expected 'cdr'");
    }
    auto schema = summary.schemas.find(channel.schema_id);
    if (schema == summary.schemas.end()) {
      throw std::runtime_error(where + ": no schema (id " + std::to_string(channel.schema_id) + ")");
    }
    if (!pf::dds::make_generated_type(schema->second.name)) {
      throw std::runtime_error(where + ": schema names unknown DDS type '" + schema->second.name + "'");
    }
    out.emplace(
        id, RecordedChannel{id, channel.topic, schema->second.name,
                            pf::logger::members_appended_since(schema->second.data, schema->second.name)});
  }
  return out;
}

std::string RecordedChannel::type_change() const {
  if (!appended_since) return type_name + " differs from this build's";
  std::string names;
  for (const auto& name : *appended_since) names += (names.empty() ? "" : ", ") + name;
  return type_name + " has gained " + names + " since";
}

void rewrite_vehicle_id(std::span<std::uint8_t> cdr, std::uint32_t vehicle) {
  if (cdr.size() < 8)
    throw std::runtime_error("CDR sample of " + std::to_string(cdr.size()) + " bytes has no vehicle_id");
  const bool little_endian = (cdr[1] & 0x01) != 0;  // CDR_LE = 0x0001, CDR_BE = 0x0000
  for (int i = 0; i < 4; ++i) {
    const int shift = little_endian ? 8 * i : 8 * (3 - i);
    cdr[4 + i] = static_cast<std::uint8_t>((vehicle >> shift) & 0xFF);
  }
}

}  // namespace pf::bag
