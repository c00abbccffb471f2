#pragma once
// Little-endian encoding of MCAP primitives. ByteReader checks every read against the bytes it
// was given, so a corrupt length can never read past a buffer; failures name the file offset.
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace pf::mcap::detail {

using Bytes = std::vector<std::byte>;

class ByteWriter {
 public:
  explicit ByteWriter(Bytes& out) : out_(out) {}
  void u8(uint8_t v) { out_.push_back(static_cast<std::byte>(v)); }
  void u16(uint16_t v) { little_endian(v, 2); }
  void u32(uint32_t v) { little_endian(v, 4); }
  void u64(uint64_t v) { little_endian(v, 8); }
  void raw(std::span<const std::byte> bytes) { out_.insert(out_.end(), bytes.begin(), bytes.end()); }
  void raw(std::string_view text);
  void string(std::string_view text);  // uint32 length prefix
  void string_map(const std::map<std::string, std::string>& map);  // uint32 byte-length prefix
  size_t size() const { return out_.size(); }
  // Overwrites a uint32/uint64 already written at `at` (for length prefixes known only later).
  void patch_u32(size_t at, uint32_t v);
  void patch_u64(size_t at, uint64_t v);

 private:
  void little_endian(uint64_t v, int bytes);
  Bytes& out_;
};

class ByteReader {
 public:
  // `base_offset` is the file offset of data[0]; `what` names the record for error messages.
  ByteReader(std::span<const std::byte> data, uint64_t base_offset, std::string what)
      : data_(data), base_(base_offset), what_(std::move(what)) {}

  uint8_t u8(std::string_view field);
  uint16_t u16(std::string_view field);
  uint32_t u32(std::string_view field);
  uint64_t u64(std::string_view field);
  std::string string(std::string_view field);
  std::span<const std::byte> bytes(uint64_t count, std::string_view field);
  std::map<std::string, std::string> string_map(std::string_view field);
  std::span<const std::byte> rest() { auto r = data_.subspan(pos_); pos_ = data_.size(); return r; }

  uint64_t remaining() const { return data_.size() - pos_; }
  uint64_t file_offset() const { return base_ + pos_; }
  const std::string& what() const { return what_; }
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  uint64_t little_endian(int bytes, std::string_view field);
  void need(uint64_t count, std::string_view field) const;

  std::span<const std::byte> data_;
  uint64_t base_;
  std::string what_;
  size_t pos_ = 0;
};

uint32_t crc32_update(uint32_t crc, std::span<const std::byte> bytes);
inline uint32_t crc32_of(std::span<const std::byte> bytes) { return crc32_update(0, bytes); }

}  // namespace pf::mcap::detail
