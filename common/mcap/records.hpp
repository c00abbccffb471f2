#pragma once
// MCAP record layouts (opcodes and field order from the MCAP v0 specification).
#include <array>
#include <cstdint>

#include "mcap/byte_io.hpp"
#include "mcap/types.hpp"

namespace pf::mcap::detail {

inline constexpr std::array<std::byte, 8> kMagic = {
    std::byte{0x89}, std::byte{'M'}, std::byte{'C'}, std::byte{'A'},
    std::byte{'P'},  std::byte{'0'}, std::byte{'\r'}, std::byte{'\n'}};

// Every record is opcode (uint8) + content length (uint64) + content.
inline constexpr uint64_t kRecordPrefixSize = 9;
inline constexpr uint64_t kFooterContentSize = 8 + 8 + 4;
inline constexpr uint64_t kFooterRecordSize = kRecordPrefixSize + kFooterContentSize;

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

const char* opcode_name(uint8_t opcode);

struct Header {
  std::string profile;
  std::string library;
};

struct Footer {
  uint64_t summary_start = 0;
  uint64_t summary_offset_start = 0;
  uint32_t summary_crc = 0;
};

struct SummaryOffset {
  uint8_t group_opcode = 0;
  uint64_t group_start = 0;
  uint64_t group_length = 0;
};

// Chunk fields up to and including the (still compressed) records.
struct ChunkHeader {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t uncompressed_size = 0;
  uint32_t uncompressed_crc = 0;
  std::string compression;
  std::span<const std::byte> records;
  uint64_t records_file_offset = 0;
};

// Writes opcode + length prefix + content produced by `fill`.
template <class Fill>
void append_record(Bytes& out, uint8_t opcode, Fill&& fill) {
  ByteWriter w(out);
  w.u8(opcode);
  const size_t length_at = w.size();
  w.u64(0);
  fill(w);
  w.patch_u64(length_at, static_cast<uint64_t>(w.size() - length_at - 8));
}

void append_header(Bytes& out, const Header& header);
void append_footer(Bytes& out, const Footer& footer);
void append_schema(Bytes& out, const Schema& schema);
void append_channel(Bytes& out, const Channel& channel);
void append_message(Bytes& out, const MessageView& message);
void append_metadata(Bytes& out, const Metadata& metadata);
void append_metadata_index(Bytes& out, const MetadataIndex& index);
void append_statistics(Bytes& out, const Statistics& stats);
void append_chunk_index(Bytes& out, const ChunkIndex& index);
void append_summary_offset(Bytes& out, const SummaryOffset& offset);
void append_data_end(Bytes& out, uint32_t data_section_crc);

// Parsers read the content of one record (without its prefix). Trailing bytes are allowed,
// because the spec lets later minor revisions append fields.
Header parse_header(ByteReader& r);
Footer parse_footer(ByteReader& r);
Schema parse_schema(ByteReader& r);
Channel parse_channel(ByteReader& r);
MessageView parse_message(ByteReader& r);
ChunkHeader parse_chunk_header(ByteReader& r);
Metadata parse_metadata(ByteReader& r);
MetadataIndex parse_metadata_index(ByteReader& r);
Statistics parse_statistics(ByteReader& r);
ChunkIndex parse_chunk_index(ByteReader& r);
SummaryOffset parse_summary_offset(ByteReader& r);
uint32_t parse_data_end(ByteReader& r);
uint16_t parse_message_index_channel(ByteReader& r);  // validates the entry array framing too

}  // namespace pf::mcap::detail
