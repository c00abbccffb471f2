#pragma once
// Shared fixtures for the pf_mcap tests: deterministic message sets and file helpers.
#include <cstdint>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mcap/reader.hpp"
#include "mcap/writer.hpp"

namespace pf::mcap {
// Lets GoogleTest (and so ctest test names) show "zstd" instead of raw enum bytes.
inline void PrintTo(Compression c, std::ostream* os) {
  *os << (c == Compression::None ? "none" : std::string(compression_name(c)));
}
}  // namespace pf::mcap

namespace pf::mcap::test {

struct Msg {
  uint16_t channel = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  std::vector<std::byte> data;
  bool operator==(const Msg&) const = default;
};

struct WrittenFile {
  std::filesystem::path path;
  std::vector<Msg> messages;
  std::map<uint16_t, uint64_t> counts;
  std::vector<uint16_t> channels;
};

// A fresh directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Payload sizes cycle through 0..max_size (both ends included); contents mix compressible runs
// and pseudo-random bytes so every codec has real work.
std::vector<Msg> make_messages(size_t count, size_t max_size, size_t channel_count);
WrittenFile write_file(const std::filesystem::path& path, const WriterOptions& options, size_t count,
                       size_t max_size, size_t channel_count = 3);

// 120 messages on 2 channels in chunks of 4 KiB, with Metadata records written while a chunk
// is open (record 0), between chunks (1: an empty map), and right before close (2, 3; 2 repeats
// the name of 0). `records` is what was written, in order.
struct MetadataFile {
  WrittenFile file;
  std::vector<Metadata> records;
};
MetadataFile write_metadata_file(const std::filesystem::path& path, Compression compression);

std::vector<std::byte> load(const std::filesystem::path& path);
void save(const std::filesystem::path& path, const std::vector<std::byte>& bytes);

// Opens with Reader and collects every message (throws whatever Reader throws).
std::vector<Msg> read_all(const std::filesystem::path& path, Summary* summary_out = nullptr);
Msg to_msg(const MessageView& view);

// A good file in the parameter's compression, its bytes and its summary: what the corruption
// and salvage tests damage.
class GoodFileTest : public ::testing::TestWithParam<Compression> {
 protected:
  // Writes `count` messages of up to `max_size` bytes in chunks of `chunk_size`; fails the test
  // unless that made more than `min_chunks` chunks (the damage must reach several).
  void write_good_file(size_t chunk_size, size_t count, size_t max_size, size_t min_chunks);

  TempDir dir_;
  WrittenFile file_;
  std::vector<std::byte> bytes_;
  Summary summary_;
};

}  // namespace pf::mcap::test
