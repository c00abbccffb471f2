#include "mcap/byte_io.hpp"

#include <zlib.h>

#include <limits>

#include "mcap/types.hpp"

namespace pf::mcap::detail {

void ByteWriter::little_endian(uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out_.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFF));
}

void ByteWriter::raw(std::string_view text) {
  const auto* p = reinterpret_cast<const std::byte*>(text.data());
  out_.insert(out_.end(), p, p + text.size());
}

void ByteWriter::string(std::string_view text) {
  u32(static_cast<uint32_t>(text.size()));
  raw(text);
}

void ByteWriter::string_map(const std::map<std::string, std::string>& map) {
  const size_t length_at = size();
  u32(0);
  for (const auto& [key, value] : map) {
    string(key);
    string(value);
  }
  patch_u32(length_at, static_cast<uint32_t>(size() - length_at - 4));
}

void ByteWriter::patch_u32(size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) out_[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
}

void ByteWriter::patch_u64(size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) out_[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
}

void ByteReader::fail(const std::string& problem) const {
  throw FormatError(file_offset(), what_ + ": " + problem);
}

void ByteReader::need(uint64_t count, std::string_view field) const {
  if (count > remaining()) {
    fail(std::string(field) + " needs " + std::to_string(count) + " bytes but only " +
         std::to_string(remaining()) + " remain in the record");
  }
}

uint64_t ByteReader::little_endian(int bytes, std::string_view field) {
  need(static_cast<uint64_t>(bytes), field);
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(data_[pos_ + i]) << (8 * i);
  pos_ += static_cast<size_t>(bytes);
  return v;
}

uint8_t ByteReader::u8(std::string_view field) { return static_cast<uint8_t>(little_endian(1, field)); }
uint16_t ByteReader::u16(std::string_view field) { return static_cast<uint16_t>(little_endian(2, field)); }
uint32_t ByteReader::u32(std::string_view field) { return static_cast<uint32_t>(little_endian(4, field)); }
uint64_t ByteReader::u64(std::string_view field) { return little_endian(8, field); }

std::span<const std::byte> ByteReader::bytes(uint64_t count, std::string_view field) {
  need(count, field);
  auto out = data_.subspan(pos_, static_cast<size_t>(count));
  pos_ += static_cast<size_t>(count);
  return out;
}

std::string ByteReader::string(std::string_view field) {
  const uint32_t length = u32(field);
  auto text = bytes(length, field);
  return std::string(reinterpret_cast<const char*>(text.data()), text.size());
}

std::map<std::string, std::string> ByteReader::string_map(std::string_view field) {
  const uint32_t length = u32(field);
  ByteReader inner(bytes(length, field), file_offset() - length, what_);
  std::map<std::string, std::string> out;
  while (inner.remaining() > 0) {
    std::string key = inner.string(std::string(field) + " key");
    std::string value = inner.string(std::string(field) + " value");
    out[std::move(key)] = std::move(value);
  }
  return out;
}

uint32_t crc32_update(uint32_t crc, std::span<const std::byte> bytes) {
  // zlib takes uInt lengths, so feed very large spans in slices.
  const auto* p = reinterpret_cast<const Bytef*>(bytes.data());
  size_t left = bytes.size();
  uLong value = crc;
  while (left > 0) {
    const auto slice = static_cast<uInt>(std::min<size_t>(left, std::numeric_limits<uInt>::max()));
    value = ::crc32(value, p, slice);
    p += slice;
    left -= slice;
  }
  return static_cast<uint32_t>(value);
}

}  // namespace pf::mcap::detail
