#include "mcap/writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "mcap/compression.hpp"
#include "mcap/records.hpp"

namespace pf::mcap {

using detail::Bytes;

Writer::~Writer() {
  try {
    close();
  } catch (...) {
    // Destructors must not throw; a caller who cares calls close() explicitly.
  }
}

bool Writer::is_open() const {
  std::lock_guard lock(mutex_);
  return file_ != nullptr;
}

void Writer::require_open(const char* what) const {
  if (file_ == nullptr)
    throw std::logic_error(std::string("mcap::Writer::") + what + " called on a writer that is not open");
}

void Writer::open(const std::filesystem::path& path, WriterOptions options) {
  std::lock_guard lock(mutex_);
  if (file_ != nullptr) throw std::logic_error("mcap::Writer::open: already open on " + path_.string());
  if (options.chunk_size == 0) throw std::invalid_argument("mcap::Writer::open: chunk_size must be > 0");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error(path.string() + ": cannot create: " + std::strerror(errno));
  file_ = f;
  path_ = path;
  options_ = std::move(options);
  position_ = 0;
  data_crc_ = 0;
  schemas_.clear();
  channels_.clear();
  stats_ = {};
  chunk_indexes_.clear();
  metadata_indexes_.clear();
  chunk_ = {};
  // A message may take a chunk past chunk_size; room for a typical one more avoids a regrowth.
  chunk_.records.reserve(static_cast<size_t>(std::min<uint64_t>(options_.chunk_size, 64u << 20)) + 4096);

  Bytes start(detail::kMagic.begin(), detail::kMagic.end());
  detail::append_header(start, {options_.profile, options_.library});
  emit(start);
}

void Writer::emit(const Bytes& bytes, bool data_section) {
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw std::runtime_error(path_.string() + ": write failed at offset " + std::to_string(position_) + ": " +
                             std::strerror(errno));
  }
  // Flushing here is what lets a killed writer leave every completed record readable.
  if (std::fflush(file_) != 0)
    throw std::runtime_error(path_.string() + ": flush failed: " + std::strerror(errno));
  if (data_section) data_crc_ = detail::crc32_update(data_crc_, bytes);
  position_ += bytes.size();
}

uint16_t Writer::add_schema(std::string name, std::string encoding, std::string data) {
  std::lock_guard lock(mutex_);
  require_open("add_schema");
  if (schemas_.size() >= std::numeric_limits<uint16_t>::max())
    throw std::length_error("mcap::Writer: too many schemas");
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), std::move(name), std::move(encoding), std::move(data)};
  Bytes record;
  detail::append_schema(record, s);
  emit(record);
  schemas_.emplace(s.id, s);
  return s.id;
}

uint16_t Writer::add_channel(uint16_t schema_id, std::string topic, std::string message_encoding,
                             std::map<std::string, std::string> metadata) {
  std::lock_guard lock(mutex_);
  require_open("add_channel");
  if (schema_id != 0 && schemas_.count(schema_id) == 0) {
    throw std::invalid_argument("mcap::Writer::add_channel(" + topic + "): unknown schema id " +
                                std::to_string(schema_id));
  }
  if (channels_.size() >= std::numeric_limits<uint16_t>::max())
    throw std::length_error("mcap::Writer: too many channels");
  // Channel ids start at 1 so that 0 never appears as a valid id in tools that treat it as unset.
  Channel c{static_cast<uint16_t>(channels_.size() + 1), schema_id, std::move(topic),
            std::move(message_encoding), std::move(metadata)};
  Bytes record;
  detail::append_channel(record, c);
  emit(record);
  channels_.emplace(c.id, c);
  return c.id;
}

void Writer::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                   const std::byte* data, size_t size) {
  std::lock_guard lock(mutex_);
  require_open("write");
  if (channels_.count(channel_id) == 0) {
    throw std::invalid_argument("mcap::Writer::write: unknown channel id " + std::to_string(channel_id));
  }
  if (data == nullptr && size != 0)
    throw std::invalid_argument("mcap::Writer::write: null data with non-zero size");
  const uint64_t offset = chunk_.records.size();
  MessageView m{channel_id, sequence, log_time_ns, publish_time_ns, std::span<const std::byte>(data, size)};
  detail::append_message(chunk_.records, m);
  if (chunk_.messages++ == 0) {
    chunk_.start_time = log_time_ns;
    chunk_.end_time = log_time_ns;
  }
  chunk_.start_time = std::min(chunk_.start_time, log_time_ns);
  chunk_.end_time = std::max(chunk_.end_time, log_time_ns);
  chunk_.index[channel_id].emplace_back(log_time_ns, offset);

  if (stats_.message_count == 0) {
    stats_.message_start_time = log_time_ns;
    stats_.message_end_time = log_time_ns;
  }
  stats_.message_start_time = std::min(stats_.message_start_time, log_time_ns);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time_ns);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];

  if (chunk_.records.size() >= options_.chunk_size) flush_chunk();
}

void Writer::write_metadata(std::string name, std::map<std::string, std::string> metadata) {
  std::lock_guard lock(mutex_);
  require_open("write_metadata");
  Metadata m{std::move(name), std::move(metadata)};
  Bytes record;
  detail::append_metadata(record, m);
  MetadataIndex index{position_, record.size(), std::move(m.name)};
  emit(record);
  metadata_indexes_.push_back(std::move(index));
  ++stats_.metadata_count;
}

void Writer::finish_chunk() {
  std::lock_guard lock(mutex_);
  require_open("finish_chunk");
  flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.messages == 0) return;
  const std::span<const std::byte> compressed = compressor_.compress(options_.compression, chunk_.records);

  ChunkIndex index;
  index.message_start_time = chunk_.start_time;
  index.message_end_time = chunk_.end_time;
  index.chunk_start_offset = position_;
  index.compression = std::string(compression_name(options_.compression));
  index.compressed_size = compressed.size();
  index.uncompressed_size = chunk_.records.size();

  Bytes& out = chunk_record_;
  out.clear();
  detail::append_record(out, detail::kChunk, [&](detail::ByteWriter& w) {
    w.u64(index.message_start_time);
    w.u64(index.message_end_time);
    w.u64(index.uncompressed_size);
    w.u32(detail::crc32_of(chunk_.records));
    w.string(index.compression);
    w.u64(compressed.size());
    w.raw(compressed);
  });
  index.chunk_length = out.size();

  const size_t index_start = out.size();
  for (auto& [channel, entries] : chunk_.index) {
    if (entries.empty()) continue;
    // Readers merge by time; keep each channel's entries sorted even if log times went backwards.
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    index.message_index_offsets[channel] = position_ + out.size();
    detail::append_record(out, detail::kMessageIndex, [&](detail::ByteWriter& w) {
      w.u16(channel);
      w.u32(static_cast<uint32_t>(entries.size() * 16));
      for (const auto& [time, offset] : entries) {
        w.u64(time);
        w.u64(offset);
      }
    });
  }
  index.message_index_length = out.size() - index_start;

  // Chunk and its indexes go out in one write so a kill rarely separates them.
  emit(out);
  chunk_indexes_.push_back(std::move(index));
  ++stats_.chunk_count;
  chunk_.records.clear();
  chunk_.messages = 0;
  for (auto& [channel, entries] : chunk_.index) entries.clear();
}

void Writer::close() {
  std::lock_guard lock(mutex_);
  if (file_ == nullptr) return;
  std::FILE* f = file_;
  try {
    flush_chunk();

    Bytes tail;
    detail::append_data_end(tail, data_crc_);
    const uint64_t summary_start = position_ + tail.size();
    const size_t summary_at = tail.size();

    std::vector<detail::SummaryOffset> groups;
    auto group = [&](uint8_t opcode, auto&& write_records) {
      const size_t start = tail.size();
      write_records();
      if (tail.size() > start) groups.push_back({opcode, position_ + start, tail.size() - start});
    };
    group(detail::kSchema, [&] {
      for (const auto& [id, s] : schemas_) detail::append_schema(tail, s);
    });
    group(detail::kChannel, [&] {
      for (const auto& [id, c] : channels_) detail::append_channel(tail, c);
    });
    stats_.schema_count = static_cast<uint16_t>(schemas_.size());
    stats_.channel_count = static_cast<uint32_t>(channels_.size());
    group(detail::kStatistics, [&] { detail::append_statistics(tail, stats_); });
    group(detail::kChunkIndex, [&] {
      for (const auto& c : chunk_indexes_) detail::append_chunk_index(tail, c);
    });
    group(detail::kMetadataIndex, [&] {
      for (const auto& m : metadata_indexes_) detail::append_metadata_index(tail, m);
    });

    const uint64_t summary_offset_start = position_ + tail.size();
    for (const auto& g : groups) detail::append_summary_offset(tail, g);

    detail::Footer footer{summary_start, summary_offset_start, 0};
    detail::append_footer(tail, footer);
    // The summary CRC covers summary start through the footer's summary_offset_start field.
    const size_t crc_end = tail.size() - 4;
    const uint32_t summary_crc = detail::crc32_of(std::span(tail).subspan(summary_at, crc_end - summary_at));
    detail::ByteWriter(tail).patch_u32(crc_end, summary_crc);
    tail.insert(tail.end(), detail::kMagic.begin(), detail::kMagic.end());
    emit(tail, false);
  } catch (...) {
    std::fclose(f);
    file_ = nullptr;
    throw;
  }
  file_ = nullptr;
  if (std::fclose(f) != 0)
    throw std::runtime_error(path_.string() + ": close failed: " + std::strerror(errno));
}

}  // namespace pf::mcap
