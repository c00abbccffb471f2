// Truncations and bit flips anywhere in a file must end in FormatError naming an offset, never a
// crash, hang or silently different data. Every byte of our files is covered by some CRC or
// structural check, so every single-bit flip is expected to be detected.
#include <gtest/gtest.h>

#include <set>

#include "mcap_test_support.hpp"

namespace pf::mcap::test {
namespace {

enum class Outcome { Identical, Different, FormatErrorWithOffset, OtherError };

Outcome try_read(const std::filesystem::path& path, const std::vector<Msg>& expected, std::string& error) {
  try {
    const std::vector<Msg> got = read_all(path);
    return got == expected ? Outcome::Identical : Outcome::Different;
  } catch (const FormatError& e) {
    error = e.what();
    return error.find("offset") != std::string::npos ? Outcome::FormatErrorWithOffset : Outcome::OtherError;
  } catch (const std::exception& e) {
    error = std::string("non-FormatError exception: ") + e.what();
    return Outcome::OtherError;
  }
}

// Positions every `step` bytes plus every byte of the first and last `edge` bytes (magic,
// header, summary tail, footer) and around each chunk start.
std::vector<size_t> probe_positions(size_t size, size_t step, size_t edge, const Summary& summary) {
  std::set<size_t> at;
  for (size_t p = 0; p < size; p += step) at.insert(p);
  for (size_t p = 0; p < std::min(edge, size); ++p) {
    at.insert(p);
    at.insert(size - 1 - p);
  }
  for (const auto& c : summary.chunk_indexes) {
    for (size_t d = 0; d < 48; ++d) at.insert(std::min<size_t>(size - 1, c.chunk_start_offset + d));
  }
  return {at.begin(), at.end()};
}

class Corruption : public GoodFileTest {
 protected:
  void SetUp() override { write_good_file(4096, 60, 2000, 5u); }
};

TEST_P(Corruption, EveryTruncationIsReportedWithAnOffset) {
  const auto path = dir_ / "cut.mcap";
  size_t probes = 0;
  for (size_t cut : probe_positions(bytes_.size(), 97, 80, summary_)) {
    save(path, std::vector<std::byte>(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(cut)));
    std::string error;
    const Outcome outcome = try_read(path, file_.messages, error);
    ASSERT_EQ(outcome, Outcome::FormatErrorWithOffset) << "cut at " << cut << ": " << error;
    ++probes;
  }
  EXPECT_GT(probes, 300u);
}

TEST_P(Corruption, EverySingleBitFlipIsDetected) {
  const auto path = dir_ / "flip.mcap";
  size_t probes = 0;
  for (size_t pos : probe_positions(bytes_.size(), 61, 64, summary_)) {
    std::vector<std::byte> bad = bytes_;
    bad[pos] ^= std::byte(1u << (pos % 8));
    save(path, bad);
    std::string error;
    const Outcome outcome = try_read(path, file_.messages, error);
    ASSERT_NE(outcome, Outcome::Different) << "flip at " << pos << " produced different data silently";
    ASSERT_NE(outcome, Outcome::OtherError) << "flip at " << pos << ": " << error;
    EXPECT_EQ(outcome, Outcome::FormatErrorWithOffset) << "flip at " << pos << " went undetected";
    ++probes;
  }
  EXPECT_GT(probes, 500u);
}

TEST_P(Corruption, SalvageSurvivesEveryBitFlip) {
  const auto path = dir_ / "flip.mcap";
  for (size_t pos : probe_positions(bytes_.size(), 131, 16, summary_)) {
    std::vector<std::byte> bad = bytes_;
    bad[pos] ^= std::byte(1u << (pos % 8));
    save(path, bad);
    std::vector<Msg> got;
    try {
      scan_salvage(path, [&](const MessageView& v) { got.push_back(to_msg(v)); });
    } catch (const FormatError& e) {
      EXPECT_LT(pos, 8u) << "only a damaged leading magic may make salvage give up: " << e.what();
      continue;
    }
    // Whatever salvage returns must be a correct prefix of what was written.
    ASSERT_LE(got.size(), file_.messages.size());
    for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], file_.messages[i]) << "flip at " << pos << ", message " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, Corruption,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4),
                         [](const auto& info) {
                           return std::string(info.param == Compression::None ? "None"
                                              : info.param == Compression::Zstd ? "Zstd" : "Lz4");
                         });

void put_u64(std::vector<std::byte>& bytes, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) bytes[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
}

class TargetedCorruption : public ::testing::Test {
 protected:
  void SetUp() override {
    WriterOptions options;
    options.chunk_size = 4096;
    file_ = write_file(dir_ / "good.mcap", options, 40, 1500, 2);
    bytes_ = load(file_.path);
    Reader r;
    r.open(file_.path);
    summary_ = r.summary();
  }
  std::string error_of(const std::vector<std::byte>& bad) {
    save(dir_ / "bad.mcap", bad);
    std::string error;
    EXPECT_EQ(try_read(dir_ / "bad.mcap", file_.messages, error), Outcome::FormatErrorWithOffset) << error;
    return error;
  }
  TempDir dir_;
  WrittenFile file_;
  std::vector<std::byte> bytes_;
  Summary summary_;
};

TEST_F(TargetedCorruption, HugeChunkLengthNamesOffsetAndEnd) {
  auto bad = bytes_;
  const uint64_t chunk = summary_.chunk_indexes.at(0).chunk_start_offset;
  put_u64(bad, chunk + 1, 99'999'999'999ull);
  const std::string error = error_of(bad);
  EXPECT_NE(error.find("offset " + std::to_string(chunk) + ": chunk record length 99999999999 runs past"), std::string::npos) << error;
}

TEST_F(TargetedCorruption, UnknownCompressionIsNamed) {
  auto bad = bytes_;
  const uint64_t chunk = summary_.chunk_indexes.at(0).chunk_start_offset;
  // Chunk content: 3 x u64 + u32 crc, then the u32-prefixed compression string "zstd".
  const size_t name_at = chunk + 9 + 28 + 4;
  ASSERT_EQ(bad[name_at + 3], std::byte{'d'});
  bad[name_at + 3] = std::byte{'x'};
  const std::string error = error_of(bad);
  EXPECT_NE(error.find("unknown compression \"zstx\""), std::string::npos) << error;
}

TEST_F(TargetedCorruption, DeclaredUncompressedSizeIsNotTrustedForAllocation) {
  auto bad = bytes_;
  const uint64_t chunk = summary_.chunk_indexes.at(0).chunk_start_offset;
  put_u64(bad, chunk + 9 + 16, 1ull << 60);  // uncompressed_size
  const std::string error = error_of(bad);
  EXPECT_NE(error.find("offset " + std::to_string(chunk)), std::string::npos) << error;
}

TEST_F(TargetedCorruption, BadMagicAndTinyFiles) {
  auto bad = bytes_;
  bad[1] = std::byte{'X'};
  EXPECT_NE(error_of(bad).find("offset 0: bad leading magic"), std::string::npos);
  EXPECT_NE(error_of({}).find("offset 0"), std::string::npos);
  EXPECT_NE(error_of(std::vector<std::byte>(bytes_.begin(), bytes_.begin() + 8)).find("too small"), std::string::npos);
}

TEST_F(TargetedCorruption, MissingFileIsARuntimeErrorNamingThePath) {
  Reader r;
  try {
    r.open(dir_ / "does_not_exist.mcap");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.mcap"), std::string::npos);
  }
}

}  // namespace
}  // namespace pf::mcap::test
