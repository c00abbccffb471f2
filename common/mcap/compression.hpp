#pragma once
#include <cstdint>
#include <span>
#include <string_view>

#include "mcap/byte_io.hpp"
#include "mcap/types.hpp"

namespace pf::mcap::detail {

Bytes compress(Compression compression, std::span<const std::byte> input);

// Decompresses chunk records. Memory grows with the output actually produced and never beyond
// `declared_size`, so a corrupt size field cannot trigger a huge allocation. Throws FormatError
// at `error_offset` on unknown compression, corrupt data or a size mismatch.
Bytes decompress(std::string_view compression, std::span<const std::byte> input,
                 uint64_t declared_size, uint64_t error_offset);

}  // namespace pf::mcap::detail
