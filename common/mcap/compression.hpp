#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "mcap/byte_io.hpp"
#include "mcap/types.hpp"

namespace pf::mcap::detail {

// For a writer that compresses chunk after chunk: the zstd context and the output buffer are
// kept, so a chunk costs no allocation and touches no fresh page (on a VM each one a trap, and
// freed megabytes make the recorder's RSS swing). A kept one gives the bytes of a fresh one.
class Compressor {
 public:
  Compressor();
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;
  // Valid until the next call.
  std::span<const std::byte> compress(Compression compression, std::span<const std::byte> input);

 private:
  struct ZstdContext;
  std::unique_ptr<ZstdContext> zstd_;
  Bytes out_;
};

// One chunk through a fresh Compressor, for callers that compress once.
Bytes compress(Compression compression, std::span<const std::byte> input);

// Decompresses chunk records. Memory grows with the output actually produced and never beyond
// `declared_size`, so a corrupt size field cannot trigger a huge allocation. Throws FormatError
// at `error_offset` on unknown compression, corrupt data or a size mismatch.
Bytes decompress(std::string_view compression, std::span<const std::byte> input, uint64_t declared_size,
                 uint64_t error_offset);

}  // namespace pf::mcap::detail
