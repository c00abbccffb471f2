#include "mcap/records.hpp"

namespace pf::mcap::detail {

const char* opcode_name(uint8_t opcode) {
  switch (opcode) {
    case kHeader: return "header";
    case kFooter: return "footer";
    case kSchema: return "schema";
    case kChannel: return "channel";
    case kMessage: return "message";
    case kChunk: return "chunk";
    case kMessageIndex: return "message index";
    case kChunkIndex: return "chunk index";
    case kAttachment: return "attachment";
    case kAttachmentIndex: return "attachment index";
    case kStatistics: return "statistics";
    case kMetadata: return "metadata";
    case kMetadataIndex: return "metadata index";
    case kSummaryOffset: return "summary offset";
    case kDataEnd: return "data end";
    default: return "unknown";
  }
}

void append_header(Bytes& out, const Header& header) {
  append_record(out, kHeader, [&](ByteWriter& w) {
    w.string(header.profile);
    w.string(header.library);
  });
}

void append_footer(Bytes& out, const Footer& footer) {
  append_record(out, kFooter, [&](ByteWriter& w) {
    w.u64(footer.summary_start);
    w.u64(footer.summary_offset_start);
    w.u32(footer.summary_crc);
  });
}

void append_schema(Bytes& out, const Schema& schema) {
  append_record(out, kSchema, [&](ByteWriter& w) {
    w.u16(schema.id);
    w.string(schema.name);
    w.string(schema.encoding);
    w.string(schema.data);  // uint32-prefixed bytes, same framing as a string
  });
}

void append_channel(Bytes& out, const Channel& channel) {
  append_record(out, kChannel, [&](ByteWriter& w) {
    w.u16(channel.id);
    w.u16(channel.schema_id);
    w.string(channel.topic);
    w.string(channel.message_encoding);
    w.string_map(channel.metadata);
  });
}

void append_message(Bytes& out, const MessageView& message) {
  append_record(out, kMessage, [&](ByteWriter& w) {
    w.u16(message.channel_id);
    w.u32(message.sequence);
    w.u64(message.log_time);
    w.u64(message.publish_time);
    w.raw(message.data);
  });
}

void append_metadata(Bytes& out, const Metadata& metadata) {
  append_record(out, kMetadata, [&](ByteWriter& w) {
    w.string(metadata.name);
    w.string_map(metadata.metadata);
  });
}

void append_metadata_index(Bytes& out, const MetadataIndex& index) {
  append_record(out, kMetadataIndex, [&](ByteWriter& w) {
    w.u64(index.offset);
    w.u64(index.length);
    w.string(index.name);
  });
}

void append_statistics(Bytes& out, const Statistics& s) {
  append_record(out, kStatistics, [&](ByteWriter& w) {
    w.u64(s.message_count);
    w.u16(s.schema_count);
    w.u32(s.channel_count);
    w.u32(s.attachment_count);
    w.u32(s.metadata_count);
    w.u32(s.chunk_count);
    w.u64(s.message_start_time);
    w.u64(s.message_end_time);
    w.u32(static_cast<uint32_t>(s.channel_message_counts.size() * (2 + 8)));
    for (const auto& [channel, count] : s.channel_message_counts) {
      w.u16(channel);
      w.u64(count);
    }
  });
}

void append_chunk_index(Bytes& out, const ChunkIndex& c) {
  append_record(out, kChunkIndex, [&](ByteWriter& w) {
    w.u64(c.message_start_time);
    w.u64(c.message_end_time);
    w.u64(c.chunk_start_offset);
    w.u64(c.chunk_length);
    w.u32(static_cast<uint32_t>(c.message_index_offsets.size() * (2 + 8)));
    for (const auto& [channel, offset] : c.message_index_offsets) {
      w.u16(channel);
      w.u64(offset);
    }
    w.u64(c.message_index_length);
    w.string(c.compression);
    w.u64(c.compressed_size);
    w.u64(c.uncompressed_size);
  });
}

void append_summary_offset(Bytes& out, const SummaryOffset& o) {
  append_record(out, kSummaryOffset, [&](ByteWriter& w) {
    w.u8(o.group_opcode);
    w.u64(o.group_start);
    w.u64(o.group_length);
  });
}

void append_data_end(Bytes& out, uint32_t data_section_crc) {
  append_record(out, kDataEnd, [&](ByteWriter& w) { w.u32(data_section_crc); });
}

Header parse_header(ByteReader& r) {
  Header h;
  h.profile = r.string("profile");
  h.library = r.string("library");
  return h;
}

Footer parse_footer(ByteReader& r) {
  Footer f;
  f.summary_start = r.u64("summary_start");
  f.summary_offset_start = r.u64("summary_offset_start");
  f.summary_crc = r.u32("summary_crc");
  return f;
}

Schema parse_schema(ByteReader& r) {
  Schema s;
  s.id = r.u16("schema id");
  s.name = r.string("schema name");
  s.encoding = r.string("schema encoding");
  s.data = r.string("schema data");
  if (s.id == 0) r.fail("schema id 0 is reserved");
  return s;
}

Channel parse_channel(ByteReader& r) {
  Channel c;
  c.id = r.u16("channel id");
  c.schema_id = r.u16("schema id");
  c.topic = r.string("topic");
  c.message_encoding = r.string("message encoding");
  c.metadata = r.string_map("metadata");
  return c;
}

MessageView parse_message(ByteReader& r) {
  MessageView m;
  m.channel_id = r.u16("channel id");
  m.sequence = r.u32("sequence");
  m.log_time = r.u64("log_time");
  m.publish_time = r.u64("publish_time");
  m.data = r.rest();
  return m;
}

ChunkHeader parse_chunk_header(ByteReader& r) {
  ChunkHeader c;
  c.message_start_time = r.u64("message_start_time");
  c.message_end_time = r.u64("message_end_time");
  c.uncompressed_size = r.u64("uncompressed_size");
  c.uncompressed_crc = r.u32("uncompressed_crc");
  c.compression = r.string("compression");
  const uint64_t length = r.u64("records length");
  if (length > r.remaining()) {
    r.fail("records length " + std::to_string(length) + " runs past the end of the record (" +
           std::to_string(r.remaining()) + " bytes left)");
  }
  c.records_file_offset = r.file_offset();
  c.records = r.bytes(length, "records");
  return c;
}

Metadata parse_metadata(ByteReader& r) {
  Metadata m;
  m.name = r.string("metadata name");
  m.metadata = r.string_map("metadata");
  return m;
}

MetadataIndex parse_metadata_index(ByteReader& r) {
  MetadataIndex i;
  i.offset = r.u64("metadata offset");
  i.length = r.u64("metadata length");
  i.name = r.string("metadata name");
  return i;
}

Statistics parse_statistics(ByteReader& r) {
  Statistics s;
  s.message_count = r.u64("message_count");
  s.schema_count = r.u16("schema_count");
  s.channel_count = r.u32("channel_count");
  s.attachment_count = r.u32("attachment_count");
  s.metadata_count = r.u32("metadata_count");
  s.chunk_count = r.u32("chunk_count");
  s.message_start_time = r.u64("message_start_time");
  s.message_end_time = r.u64("message_end_time");
  const uint32_t length = r.u32("channel_message_counts length");
  const uint64_t at = r.file_offset();
  ByteReader entries(r.bytes(length, "channel_message_counts"), at, r.what());
  while (entries.remaining() > 0) {
    const uint16_t channel = entries.u16("channel id");
    s.channel_message_counts[channel] = entries.u64("message count");
  }
  return s;
}

ChunkIndex parse_chunk_index(ByteReader& r) {
  ChunkIndex c;
  c.message_start_time = r.u64("message_start_time");
  c.message_end_time = r.u64("message_end_time");
  c.chunk_start_offset = r.u64("chunk_start_offset");
  c.chunk_length = r.u64("chunk_length");
  const uint32_t length = r.u32("message_index_offsets length");
  const uint64_t at = r.file_offset();
  ByteReader entries(r.bytes(length, "message_index_offsets"), at, r.what());
  while (entries.remaining() > 0) {
    const uint16_t channel = entries.u16("channel id");
    c.message_index_offsets[channel] = entries.u64("message index offset");
  }
  c.message_index_length = r.u64("message_index_length");
  c.compression = r.string("compression");
  c.compressed_size = r.u64("compressed_size");
  c.uncompressed_size = r.u64("uncompressed_size");
  return c;
}

SummaryOffset parse_summary_offset(ByteReader& r) {
  SummaryOffset o;
  o.group_opcode = r.u8("group_opcode");
  o.group_start = r.u64("group_start");
  o.group_length = r.u64("group_length");
  return o;
}

uint32_t parse_data_end(ByteReader& r) { return r.u32("data_section_crc"); }

uint16_t parse_message_index_channel(ByteReader& r) {
  const uint16_t channel = r.u16("channel id");
  const uint32_t length = r.u32("records length");
  r.bytes(length, "records");
  if (length % 16 != 0) r.fail("records length " + std::to_string(length) + " is not a multiple of 16");
  return channel;
}

}  // namespace pf::mcap::detail
