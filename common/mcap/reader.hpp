#pragma once
// MCAP v0 reader that validates every CRC it can and reports malformed input as FormatError
// ("offset N: problem"). Also salvage of files that lack a summary/footer.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mcap/types.hpp"
#include "mcap/writer.hpp"

namespace pf::mcap {

namespace detail {
class RandomAccessFile;
}

using MessageCallback = std::function<void(const MessageView&)>;
using MetadataCallback = std::function<void(const Metadata&)>;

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
  // The Metadata records, name -> entries; a name that occurs more than once (the spec allows
  // it) merges its records in file order, a later value replacing an earlier one of its key.
  // Read at open(): through the summary's Metadata Index records, or found by the scan of a
  // file without summary.
  const std::map<std::string, std::map<std::string, std::string>>& metadata() const;
  // The same records one by one, in file order.
  const std::vector<Metadata>& metadata_records() const;
  // Every message in file order. Verifies chunk CRCs, decompression and the data section CRC
  // (the latter is only known at the end, so a FormatError can follow some delivered messages).
  void for_each_message(const MessageCallback& callback) const;

 private:
  void read_summary(uint64_t footer_offset, uint64_t header_end, uint64_t summary_start,
                    uint64_t summary_offset_start, uint32_t summary_crc);
  void rebuild_summary();
  void read_indexed_metadata();
  void scan_metadata();

  std::unique_ptr<detail::RandomAccessFile> file_;
  Summary summary_;
  std::vector<Metadata> metadata_records_;
  std::map<std::string, std::map<std::string, std::string>> metadata_;
  uint64_t data_limit_ = 0;
};

// Reads a possibly damaged file (e.g. writer killed before close()): walks records from the
// start, delivers the messages of every complete, CRC-valid chunk (and out-of-chunk messages),
// and stops at the first incomplete or invalid record. Throws FormatError only when the file
// is not MCAP at all (bad leading magic). Metadata records before that point go to
// `on_metadata` (if set).
RecoveryReport scan_salvage(const std::filesystem::path& path, const MessageCallback& callback,
                            const MetadataCallback& on_metadata = {});

// Writes everything scan_salvage finds into a complete, indexed MCAP file at `out`.
RecoveryReport recover(const std::filesystem::path& in, const std::filesystem::path& out, WriterOptions options = {});

}  // namespace pf::mcap
