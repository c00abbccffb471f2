#include "mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

namespace pf::mcap::detail {
namespace {

constexpr int kZstdLevel = 3;  // zstd's default: fast enough for live logging, good ratio
constexpr size_t kInitialOutput = 64 * 1024;

// Drives a streaming decoder into a buffer that doubles on demand, capped at the declared size.
// `step(dst, dst_capacity, produced, consumed)` returns true once the stream is complete.
template <class Step>
Bytes grow_decode(std::string_view codec, std::span<const std::byte> input, uint64_t declared,
                  uint64_t error_offset, Step&& step) {
  auto fail = [&](const std::string& problem) -> void {
    throw FormatError(error_offset, std::string(codec) + " chunk: " + problem);
  };
  Bytes out(static_cast<size_t>(
      std::min<uint64_t>(declared, std::max<uint64_t>(kInitialOutput, input.size() * 4))));
  size_t produced = 0;
  size_t consumed = 0;
  bool done = false;
  while (!done) {
    if (produced == out.size()) {
      if (out.size() >= declared) {
        // Output is full: probe with a scratch byte to tell "finished" from "too much data".
        std::byte scratch[1];
        size_t probe_out = 0;
        size_t probe_in = 0;
        done = step(scratch, 1, probe_out, probe_in, input.subspan(consumed));
        consumed += probe_in;
        if (probe_out > 0)
          fail("decompresses to more than the declared uncompressed_size " + std::to_string(declared));
        if (!done && probe_in == 0) fail("data ends before the compressed stream is complete");
        continue;
      }
      out.resize(static_cast<size_t>(std::min<uint64_t>(declared, out.size() * 2 + 1)));
    }
    size_t step_out = 0;
    size_t step_in = 0;
    done = step(out.data() + produced, out.size() - produced, step_out, step_in, input.subspan(consumed));
    produced += step_out;
    consumed += step_in;
    if (!done && step_out == 0 && step_in == 0) fail("data ends before the compressed stream is complete");
  }
  if (consumed != input.size())
    fail(std::to_string(input.size() - consumed) + " trailing bytes after the compressed stream");
  if (produced != declared) {
    fail("decompressed size " + std::to_string(produced) + " differs from declared uncompressed_size " +
         std::to_string(declared));
  }
  out.resize(produced);
  return out;
}

Bytes decompress_zstd(std::span<const std::byte> input, uint64_t declared, uint64_t error_offset) {
  std::unique_ptr<ZSTD_DCtx, size_t (*)(ZSTD_DCtx*)> ctx(ZSTD_createDCtx(), ZSTD_freeDCtx);
  if (!ctx) throw std::runtime_error("zstd: cannot create decompression context");
  bool frame_open = false;
  return grow_decode(
      "zstd", input, declared, error_offset,
      [&](std::byte* dst, size_t cap, size_t& produced, size_t& consumed, std::span<const std::byte> src) {
        if (src.empty() && !frame_open) return true;
        ZSTD_inBuffer in{src.data(), src.size(), 0};
        ZSTD_outBuffer out{dst, cap, 0};
        const size_t ret = ZSTD_decompressStream(ctx.get(), &out, &in);
        if (ZSTD_isError(ret)) {
          throw FormatError(error_offset,
                            std::string("zstd chunk: corrupt data (") + ZSTD_getErrorName(ret) + ")");
        }
        produced = out.pos;
        consumed = in.pos;
        frame_open = ret != 0;
        return !frame_open && in.pos == in.size;
      });
}

Bytes decompress_lz4(std::span<const std::byte> input, uint64_t declared, uint64_t error_offset) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    throw std::runtime_error("lz4: cannot create decompression context");
  }
  std::unique_ptr<LZ4F_dctx, LZ4F_errorCode_t (*)(LZ4F_dctx*)> ctx(raw, LZ4F_freeDecompressionContext);
  bool frame_open = false;
  return grow_decode(
      "lz4", input, declared, error_offset,
      [&](std::byte* dst, size_t cap, size_t& produced, size_t& consumed, std::span<const std::byte> src) {
        if (src.empty() && !frame_open) return true;
        size_t out_size = cap;
        size_t in_size = src.size();
        const size_t ret = LZ4F_decompress(ctx.get(), dst, &out_size, src.data(), &in_size, nullptr);
        if (LZ4F_isError(ret)) {
          throw FormatError(error_offset,
                            std::string("lz4 chunk: corrupt data (") + LZ4F_getErrorName(ret) + ")");
        }
        produced = out_size;
        consumed = in_size;
        frame_open = ret != 0;
        return !frame_open && in_size == src.size();
      });
}

}  // namespace

struct Compressor::ZstdContext {
  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  ~ZstdContext() { ZSTD_freeCCtx(cctx); }
};

Compressor::Compressor() : zstd_(std::make_unique<ZstdContext>()) {
  if (zstd_->cctx == nullptr) throw std::runtime_error("zstd: cannot create a compression context");
}

Compressor::~Compressor() = default;

std::span<const std::byte> Compressor::compress(Compression compression, std::span<const std::byte> input) {
  // Grown, never shrunk: after the first chunk of the largest size, no allocation.
  const auto room = [&](size_t bound) {
    if (out_.size() < bound) out_.resize(bound);
  };
  size_t n = 0;
  switch (compression) {
    case Compression::None:
      return input;
    case Compression::Zstd:
      room(ZSTD_compressBound(input.size()));
      n = ZSTD_compressCCtx(zstd_->cctx, out_.data(), out_.size(), input.data(), input.size(), kZstdLevel);
      if (ZSTD_isError(n))
        throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
      return std::span<const std::byte>(out_.data(), n);
    case Compression::Lz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = input.size();
      room(LZ4F_compressFrameBound(input.size(), &prefs));
      n = LZ4F_compressFrame(out_.data(), out_.size(), input.data(), input.size(), &prefs);
      if (LZ4F_isError(n))
        throw std::runtime_error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
      return std::span<const std::byte>(out_.data(), n);
    }
  }
  throw std::invalid_argument("unknown compression enum value");
}

Bytes compress(Compression compression, std::span<const std::byte> input) {
  Compressor once;
  const std::span<const std::byte> out = once.compress(compression, input);
  return Bytes(out.begin(), out.end());
}

Bytes decompress(std::string_view compression, std::span<const std::byte> input, uint64_t declared_size,
                 uint64_t error_offset) {
  const auto kind = compression_from_name(compression);
  if (!kind) throw FormatError(error_offset, "unknown compression \"" + std::string(compression) + "\"");
  switch (*kind) {
    case Compression::None:
      if (input.size() != declared_size) {
        throw FormatError(error_offset, "uncompressed chunk holds " + std::to_string(input.size()) +
                                            " bytes but declares uncompressed_size " +
                                            std::to_string(declared_size));
      }
      return Bytes(input.begin(), input.end());
    case Compression::Zstd:
      return decompress_zstd(input, declared_size, error_offset);
    case Compression::Lz4:
      return decompress_lz4(input, declared_size, error_offset);
  }
  throw FormatError(error_offset, "unknown compression");
}

}  // namespace pf::mcap::detail
