#pragma once
// Positional reads from a file whose size is fixed at open, so every read is checked against
// the real end of the file before any buffer is allocated.
#include <filesystem>

#include "mcap/byte_io.hpp"

namespace pf::mcap::detail {

class RandomAccessFile {
 public:
  explicit RandomAccessFile(const std::filesystem::path& path);  // throws std::runtime_error
  ~RandomAccessFile();
  RandomAccessFile(const RandomAccessFile&) = delete;
  RandomAccessFile& operator=(const RandomAccessFile&) = delete;

  uint64_t size() const { return size_; }
  const std::filesystem::path& path() const { return path_; }
  // Reads exactly `count` bytes at `offset`; throws FormatError if that passes the end of file.
  Bytes read(uint64_t offset, uint64_t count, const char* what) const;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

}  // namespace pf::mcap::detail
