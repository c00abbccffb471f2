#pragma once
// MCAP v0 reader that validates every CRC it can and reports malformed input as FormatError
// ("offset N: problem"). Also salvage of files that lack a summary/footer.
#include <filesystem>
#include <functional>
#include <memory>

#include "mcap/types.hpp"
#include "mcap/writer.hpp"

namespace pf::mcap {

namespace detail {
class RandomAccessFile;
}

using MessageCallback = std::function<void(const MessageView&)>;

class Reader {
 public:
  Reader();
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Checks magic, header, footer and (if present) the summary with its CRC. A file without a
  // summary is scanned once to build one. Throws FormatError on malformed input, and
  // std::runtime_error if the file cannot be read at all.
  void open(const std::filesystem::path& path);
  const Summary& summary() const;
  // Every message in file order. Verifies chunk CRCs, decompression and the data section CRC
  // (the latter is only known at the end, so a FormatError can follow some delivered messages).
  void for_each_message(const MessageCallback& callback) const;

 private:
  void read_summary(uint64_t footer_offset, uint64_t header_end, uint64_t summary_start,
                    uint64_t summary_offset_start, uint32_t summary_crc);
  void rebuild_summary();

  std::unique_ptr<detail::RandomAccessFile> file_;
  Summary summary_;
  uint64_t data_limit_ = 0;
};

// Reads a possibly damaged file (e.g. writer killed before close()): walks records from the
// start, delivers the messages of every complete, CRC-valid chunk (and out-of-chunk messages),
// and stops at the first incomplete or invalid record. Throws FormatError only when the file
// is not MCAP at all (bad leading magic).
RecoveryReport scan_salvage(const std::filesystem::path& path, const MessageCallback& callback);

// Writes everything scan_salvage finds into a complete, indexed MCAP file at `out`.
RecoveryReport recover(const std::filesystem::path& in, const std::filesystem::path& out, WriterOptions options = {});

}  // namespace pf::mcap
