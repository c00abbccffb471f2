#include <gtest/gtest.h>

#include <thread>

#include "mcap/compression.hpp"
#include "mcap_test_support.hpp"

namespace pf::mcap::test {
namespace {

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, MessagesAndSummaryMatchWhatWasWritten) {
  TempDir dir;
  WriterOptions options;
  options.compression = GetParam();
  options.chunk_size = 32 * 1024;
  options.profile = "passiflight-test";
  const WrittenFile f = write_file(dir / "rt.mcap", options, 300, 10 * 1024, 3);

  Summary summary;
  const std::vector<Msg> read = read_all(f.path, &summary);
  ASSERT_EQ(read.size(), f.messages.size());
  for (size_t i = 0; i < read.size(); ++i) ASSERT_EQ(read[i], f.messages[i]) << "message " << i;

  EXPECT_TRUE(summary.has_summary);
  EXPECT_TRUE(summary.has_statistics_record);
  EXPECT_EQ(summary.profile, "passiflight-test");
  EXPECT_EQ(summary.library, "passiflight");
  const Statistics& st = summary.statistics;
  EXPECT_EQ(st.message_count, f.messages.size());
  EXPECT_EQ(st.channel_message_counts, f.counts);
  EXPECT_EQ(st.message_start_time, f.messages.front().log_time);
  EXPECT_EQ(st.message_end_time, f.messages.back().log_time);
  EXPECT_EQ(st.schema_count, 1u);
  EXPECT_EQ(st.channel_count, 3u);
  EXPECT_GT(st.chunk_count, 20u);  // ~1.5 MB of payload in 32 KiB chunks
  ASSERT_EQ(summary.chunk_indexes.size(), st.chunk_count);
  for (const auto& c : summary.chunk_indexes) {
    EXPECT_EQ(c.compression, compression_name(GetParam()));
    EXPECT_FALSE(c.message_index_offsets.empty());
    EXPECT_LE(c.message_start_time, c.message_end_time);
  }
  ASSERT_EQ(summary.schemas.size(), 1u);
  EXPECT_EQ(summary.schemas.at(1).encoding, "omgidl");
  ASSERT_EQ(summary.channels.size(), 3u);
  EXPECT_EQ(summary.channels.at(2).topic, "/topic_1");
  EXPECT_EQ(summary.channels.at(2).message_encoding, "cdr");
  EXPECT_EQ(summary.channels.at(2).metadata.at("index"), "1");
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, RoundTrip,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4),
                         [](const auto& info) {
                           switch (info.param) {
                             case Compression::None:
                               return std::string("None");
                             case Compression::Zstd:
                               return std::string("Zstd");
                             case Compression::Lz4:
                               return std::string("Lz4");
                           }
                           return std::string("Unknown");
                         });

TEST_P(RoundTrip, AKeptCompressorGivesTheBytesOfAFreshOneChunkAfterChunk) {
  // Large, small, empty, then large again: the kept buffer is bigger than the output each time
  // but one, and must never leak a byte of an earlier chunk.
  detail::Compressor kept;
  uint32_t seed = 7;
  for (const size_t size : {size_t{300'000}, size_t{5'000}, size_t{0}, size_t{1'000'000}, size_t{17}}) {
    detail::Bytes input(size);
    for (auto& b : input) {
      seed = seed * 1664525u + 1013904223u;
      b = static_cast<std::byte>((seed >> 24) % 16);  // compressible, not trivially
    }
    const detail::Bytes fresh = detail::compress(GetParam(), input);
    const auto view = kept.compress(GetParam(), input);
    ASSERT_EQ(detail::Bytes(view.begin(), view.end()), fresh) << size << " bytes";
    EXPECT_EQ(detail::decompress(compression_name(GetParam()), view, size, 0), input) << size << " bytes";
  }
}

TEST(Writer, EmptyFileIsValid) {
  TempDir dir;
  Writer w;
  w.open(dir / "empty.mcap");
  w.close();
  Summary summary;
  EXPECT_TRUE(read_all(dir / "empty.mcap", &summary).empty());
  EXPECT_TRUE(summary.has_summary);
  EXPECT_EQ(summary.statistics.message_count, 0u);
  EXPECT_EQ(summary.statistics.chunk_count, 0u);
}

TEST(Writer, CloseIsIdempotentAndWritesAfterCloseAreRejected) {
  TempDir dir;
  Writer w;
  w.open(dir / "c.mcap");
  const uint16_t ch = w.add_channel(0, "/raw", "cdr");
  const std::byte b{7};
  w.write(ch, 0, 1, 1, &b, 1);
  w.close();
  EXPECT_NO_THROW(w.close());
  EXPECT_THROW(w.write(ch, 1, 2, 2, &b, 1), std::logic_error);
  EXPECT_EQ(read_all(dir / "c.mcap").size(), 1u);
}

TEST(Writer, RejectsUnknownIds) {
  TempDir dir;
  Writer w;
  w.open(dir / "u.mcap");
  EXPECT_THROW(w.add_channel(9, "/x", "cdr"), std::invalid_argument);
  const std::byte b{1};
  EXPECT_THROW(w.write(42, 0, 0, 0, &b, 1), std::invalid_argument);
}

TEST(Writer, DestructorClosesTheFile) {
  TempDir dir;
  {
    Writer w;
    w.open(dir / "d.mcap");
    const uint16_t ch = w.add_channel(0, "/raw", "cdr");
    const std::byte b{7};
    w.write(ch, 0, 1, 1, &b, 1);
  }
  EXPECT_EQ(read_all(dir / "d.mcap").size(), 1u);
}

TEST(Writer, ConcurrentWritesAreAllRecordedInPerThreadOrder) {
  TempDir dir;
  WriterOptions options;
  options.chunk_size = 8 * 1024;
  Writer w;
  w.open(dir / "mt.mcap", options);
  constexpr int kThreads = 4;
  constexpr uint32_t kPerThread = 500;
  std::vector<uint16_t> channels;
  for (int t = 0; t < kThreads; ++t) channels.push_back(w.add_channel(0, "/t" + std::to_string(t), "cdr"));
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      std::vector<std::byte> payload(37, std::byte(t));
      for (uint32_t i = 0; i < kPerThread; ++i) w.write(channels[t], i, i, i, payload.data(), payload.size());
    });
  }
  for (auto& th : threads) th.join();
  w.close();

  std::map<uint16_t, uint32_t> next;
  Summary summary;
  for (const Msg& m : read_all(dir / "mt.mcap", &summary)) {
    EXPECT_EQ(m.sequence, next[m.channel]++);
    ASSERT_EQ(m.data.size(), 37u);
    EXPECT_EQ(m.data[0], std::byte(m.channel - channels[0]));
  }
  for (uint16_t ch : channels) EXPECT_EQ(next[ch], kPerThread);
  EXPECT_EQ(summary.statistics.message_count, kThreads * kPerThread);
}

// Footer record + closing magic: where the footer starts in a complete file.
size_t footer_offset(const std::vector<std::byte>& bytes) { return bytes.size() - 8 - 29; }

uint64_t get_u64(const std::vector<std::byte>& bytes, size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(bytes[at + i]) << (8 * i);
  return v;
}

// Keeps the data section (through DataEnd) and appends a footer that announces no summary.
std::vector<std::byte> without_summary(std::vector<std::byte> bytes) {
  const uint64_t summary_start = get_u64(bytes, footer_offset(bytes) + 9);
  EXPECT_GT(summary_start, 0u);
  bytes.resize(summary_start);
  const std::byte footer[29] = {std::byte{0x02}, std::byte{20}};  // opcode, length 20, all offsets/CRC zero
  bytes.insert(bytes.end(), std::begin(footer), std::end(footer));
  const std::byte magic[8] = {std::byte{0x89}, std::byte{'M'}, std::byte{'C'},  std::byte{'A'},
                              std::byte{'P'},  std::byte{'0'}, std::byte{'\r'}, std::byte{'\n'}};
  bytes.insert(bytes.end(), std::begin(magic), std::end(magic));
  return bytes;
}

TEST(Reader, FileWithoutSummaryIsIndexedByScanning) {
  TempDir dir;
  WriterOptions options;
  options.chunk_size = 4096;
  const WrittenFile f = write_file(dir / "full.mcap", options, 80, 1500);
  Reader full;
  full.open(f.path);
  const Summary expected = full.summary();

  save(dir / "nosummary.mcap", without_summary(load(f.path)));

  Summary rebuilt;
  EXPECT_EQ(read_all(dir / "nosummary.mcap", &rebuilt), f.messages);
  EXPECT_FALSE(rebuilt.has_summary);
  EXPECT_EQ(rebuilt.statistics.message_count, expected.statistics.message_count);
  EXPECT_EQ(rebuilt.statistics.channel_message_counts, expected.statistics.channel_message_counts);
  EXPECT_EQ(rebuilt.statistics.chunk_count, expected.statistics.chunk_count);
  EXPECT_EQ(rebuilt.channels, expected.channels);
  ASSERT_EQ(rebuilt.chunk_indexes.size(), expected.chunk_indexes.size());
  for (size_t i = 0; i < rebuilt.chunk_indexes.size(); ++i) {
    EXPECT_EQ(rebuilt.chunk_indexes[i].chunk_start_offset, expected.chunk_indexes[i].chunk_start_offset);
    EXPECT_EQ(rebuilt.chunk_indexes[i].chunk_length, expected.chunk_indexes[i].chunk_length);
    EXPECT_EQ(rebuilt.chunk_indexes[i].message_index_offsets,
              expected.chunk_indexes[i].message_index_offsets);
    EXPECT_EQ(rebuilt.chunk_indexes[i].message_index_length, expected.chunk_indexes[i].message_index_length);
  }
}

class MetadataRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(MetadataRoundTrip, RecordsAreReadBackThroughTheSummaryIndex) {
  TempDir dir;
  const MetadataFile mf = write_metadata_file(dir / "meta.mcap", GetParam());
  Reader r;
  r.open(mf.file.path);
  std::vector<Msg> read;
  r.for_each_message([&](const MessageView& v) { read.push_back(to_msg(v)); });
  EXPECT_EQ(read, mf.file.messages);

  const Summary& summary = r.summary();
  EXPECT_TRUE(summary.has_summary);
  EXPECT_EQ(r.metadata_records(), mf.records);
  EXPECT_EQ(summary.statistics.metadata_count, mf.records.size());
  const std::map<std::string, std::map<std::string, std::string>> merged = {
      {"run", {{"vehicle", "2"}, {"operator", "bench"}, {"note", mf.records[2].metadata.at("note")}}},
      {"empty", {}},
      {"passiflight.gaps", {{"pf/vehicle/imu", "4"}, {"pf/sim/truth", "0"}}},
  };
  EXPECT_EQ(r.metadata(), merged);
}

TEST_P(MetadataRoundTrip, SummaryIndexPointsAtEachRecordOutsideTheChunks) {
  TempDir dir;
  const MetadataFile mf = write_metadata_file(dir / "meta.mcap", GetParam());
  const std::vector<std::byte> bytes = load(mf.file.path);
  Reader r;
  r.open(mf.file.path);
  const Summary& summary = r.summary();
  ASSERT_EQ(summary.metadata_indexes.size(), mf.records.size());
  ASSERT_GT(summary.chunk_indexes.size(), 5u);
  uint64_t previous = 0;
  for (size_t i = 0; i < mf.records.size(); ++i) {
    const MetadataIndex& index = summary.metadata_indexes[i];
    EXPECT_EQ(index.name, mf.records[i].name);
    EXPECT_GT(index.offset, previous) << "indexes are in file order";
    previous = index.offset;
    ASSERT_LE(index.offset + index.length, footer_offset(bytes));
    EXPECT_EQ(bytes[index.offset], std::byte{0x0C})
        << "index " << i << " does not point at a metadata record";
    EXPECT_EQ(get_u64(bytes, index.offset + 1), index.length - 9);
    for (const auto& c : summary.chunk_indexes) {
      const bool inside =
          index.offset >= c.chunk_start_offset && index.offset < c.chunk_start_offset + c.chunk_length;
      EXPECT_FALSE(inside) << "metadata " << i << " inside the chunk at " << c.chunk_start_offset;
    }
  }
  // A record written while a chunk is open lands before that chunk: the first one, and the last
  // ones, which precede the chunk close() completes.
  const auto& chunks = summary.chunk_indexes;
  EXPECT_LT(summary.metadata_indexes[0].offset, chunks[0].chunk_start_offset);
  EXPECT_GT(summary.metadata_indexes[3].offset, chunks[chunks.size() - 2].chunk_start_offset);
  EXPECT_LT(summary.metadata_indexes[3].offset, chunks.back().chunk_start_offset);
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, MetadataRoundTrip,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4),
                         [](const auto& info) {
                           return std::string(info.param == Compression::None   ? "None"
                                              : info.param == Compression::Zstd ? "Zstd"
                                                                                : "Lz4");
                         });

TEST(Metadata, FileWithoutSummaryExposesItByScanning) {
  TempDir dir;
  const MetadataFile mf = write_metadata_file(dir / "meta.mcap", Compression::Zstd);
  Reader full;
  full.open(mf.file.path);
  save(dir / "nosummary.mcap", without_summary(load(mf.file.path)));

  Reader r;
  r.open(dir / "nosummary.mcap");
  EXPECT_FALSE(r.summary().has_summary);
  EXPECT_EQ(r.metadata_records(), mf.records);
  EXPECT_EQ(r.metadata(), full.metadata());
  EXPECT_EQ(r.summary().metadata_indexes, full.summary().metadata_indexes);
  EXPECT_EQ(r.summary().statistics.metadata_count, mf.records.size());
}

TEST(Metadata, FileWithoutAnyHasNone) {
  TempDir dir;
  WriterOptions options;
  const WrittenFile f = write_file(dir / "plain.mcap", options, 20, 100);
  Reader r;
  r.open(f.path);
  EXPECT_TRUE(r.metadata().empty());
  EXPECT_TRUE(r.metadata_records().empty());
  EXPECT_TRUE(r.summary().metadata_indexes.empty());
  EXPECT_EQ(r.summary().statistics.metadata_count, 0u);
  Reader unopened;
  EXPECT_THROW(unopened.metadata(), std::logic_error);
}

TEST(Metadata, WritingAfterCloseIsRejected) {
  TempDir dir;
  Writer w;
  EXPECT_THROW(w.write_metadata("x", {}), std::logic_error);
  w.open(dir / "m.mcap");
  w.close();
  EXPECT_THROW(w.write_metadata("x", {}), std::logic_error);
}

// With the summary CRC switched off (0 = not set), only the index checks stand between a bad
// Metadata Index and wrong metadata.
TEST(Metadata, MisplacedIndexIsAFormatErrorNamingTheOffset) {
  TempDir dir;
  const MetadataFile mf = write_metadata_file(dir / "meta.mcap", Compression::None);
  Reader good;
  good.open(mf.file.path);
  const MetadataIndex first = good.summary().metadata_indexes.at(0);
  const uint64_t chunk = good.summary().chunk_indexes.at(1).chunk_start_offset;
  std::vector<std::byte> bytes = load(mf.file.path);
  const size_t crc_at = footer_offset(bytes) + 9 + 16;
  for (size_t i = 0; i < 4; ++i) bytes[crc_at + i] = std::byte{0};
  // The index record's content starts with the record's offset then its length.
  size_t index_at = 0;
  for (size_t p = get_u64(bytes, footer_offset(bytes) + 9); p + 16 <= footer_offset(bytes); ++p) {
    if (get_u64(bytes, p) == first.offset && get_u64(bytes, p + 8) == first.length) index_at = p;
  }
  ASSERT_GT(index_at, 0u);

  auto error_of = [&](uint64_t offset, uint64_t length) {
    std::vector<std::byte> bad = bytes;
    for (int i = 0; i < 8; ++i) {
      bad[index_at + i] = static_cast<std::byte>((offset >> (8 * i)) & 0xFF);
      bad[index_at + 8 + i] = static_cast<std::byte>((length >> (8 * i)) & 0xFF);
    }
    save(dir / "bad.mcap", bad);
    Reader r;
    try {
      r.open(dir / "bad.mcap");
    } catch (const FormatError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(
      error_of(chunk, first.length)
          .find("offset " + std::to_string(chunk) + ": metadata index \"run\" points at a chunk record"),
      std::string::npos)
      << error_of(chunk, first.length);
  EXPECT_NE(error_of(first.offset, first.length + 1).find("disagrees with its index"), std::string::npos);
  EXPECT_NE(error_of(first.offset, 1ull << 40).find("outside the data section"), std::string::npos);
  EXPECT_NE(error_of(first.offset, 3).find("outside the data section"), std::string::npos);
  EXPECT_EQ(error_of(first.offset, first.length), "no error");
}

// Every byte of the metadata records and of the summary is covered by the data section CRC or the
// summary CRC: no flip there can change what a reader returns.
TEST(Metadata, EveryBitFlipInMetadataOrSummaryIsDetected) {
  TempDir dir;
  const MetadataFile mf = write_metadata_file(dir / "meta.mcap", Compression::Zstd);
  const std::vector<std::byte> bytes = load(mf.file.path);
  Reader good;
  good.open(mf.file.path);
  std::vector<size_t> positions;
  for (const auto& index : good.summary().metadata_indexes) {
    for (uint64_t p = index.offset; p < index.offset + index.length; ++p) positions.push_back(p);
  }
  for (size_t p = get_u64(bytes, footer_offset(bytes) + 9); p < bytes.size(); ++p) positions.push_back(p);
  for (size_t pos : positions) {
    std::vector<std::byte> bad = bytes;
    bad[pos] ^= std::byte(1u << (pos % 8));
    save(dir / "flip.mcap", bad);
    try {
      Reader r;
      r.open(dir / "flip.mcap");
      r.for_each_message([](const MessageView&) {});
      ADD_FAILURE() << "flip at " << pos << " went undetected";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("offset"), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(positions.size(), 300u);
}

}  // namespace
}  // namespace pf::mcap::test
