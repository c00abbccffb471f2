#include <gtest/gtest.h>

#include <thread>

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
                             case Compression::None: return std::string("None");
                             case Compression::Zstd: return std::string("Zstd");
                             case Compression::Lz4: return std::string("Lz4");
                           }
                           return std::string("Unknown");
                         });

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

TEST(Reader, FileWithoutSummaryIsIndexedByScanning) {
  TempDir dir;
  WriterOptions options;
  options.chunk_size = 4096;
  const WrittenFile f = write_file(dir / "full.mcap", options, 80, 1500);
  Reader full;
  full.open(f.path);
  const Summary expected = full.summary();

  // Keep the data section (through DataEnd) and append a footer that announces no summary.
  std::vector<std::byte> bytes = load(f.path);
  const size_t footer_at = bytes.size() - 8 - 29;  // footer record + closing magic
  uint64_t summary_start = 0;
  for (int i = 0; i < 8; ++i) summary_start |= static_cast<uint64_t>(bytes[footer_at + 9 + i]) << (8 * i);
  ASSERT_GT(summary_start, 0u);
  bytes.resize(summary_start);
  const std::byte footer[29] = {std::byte{0x02}, std::byte{20}};  // opcode, length 20, all offsets/CRC zero
  bytes.insert(bytes.end(), std::begin(footer), std::end(footer));
  const std::byte magic[8] = {std::byte{0x89}, std::byte{'M'}, std::byte{'C'}, std::byte{'A'},
                              std::byte{'P'},  std::byte{'0'}, std::byte{'\r'}, std::byte{'\n'}};
  bytes.insert(bytes.end(), std::begin(magic), std::end(magic));
  save(dir / "nosummary.mcap", bytes);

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
    EXPECT_EQ(rebuilt.chunk_indexes[i].message_index_offsets, expected.chunk_indexes[i].message_index_offsets);
    EXPECT_EQ(rebuilt.chunk_indexes[i].message_index_length, expected.chunk_indexes[i].message_index_length);
  }
}

}  // namespace
}  // namespace pf::mcap::test
