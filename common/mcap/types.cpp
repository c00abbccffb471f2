#include "mcap/types.hpp"

namespace pf::mcap {

std::string_view compression_name(Compression compression) {
  switch (compression) {
    case Compression::None: return "";
    case Compression::Zstd: return "zstd";
    case Compression::Lz4: return "lz4";
  }
  return "?";
}

std::optional<Compression> compression_from_name(std::string_view name) {
  if (name.empty()) return Compression::None;
  if (name == "zstd") return Compression::Zstd;
  if (name == "lz4") return Compression::Lz4;
  return std::nullopt;
}

FormatError::FormatError(uint64_t offset, const std::string& problem)
    : std::runtime_error("offset " + std::to_string(offset) + ": " + problem), offset_(offset) {}

}  // namespace pf::mcap
