#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "mcap_test_support.hpp"

namespace pf::mcap::test {
namespace {

// Messages held by chunks that end at or before `cut` (the ones salvage must return).
size_t messages_in_complete_chunks(const Summary& summary, const WrittenFile& f, uint64_t cut) {
  size_t count = 0;
  size_t index = 0;
  for (const auto& c : summary.chunk_indexes) {
    // Chunks hold consecutive runs of messages, in order; their times bound the run.
    size_t in_chunk = 0;
    while (index < f.messages.size() && f.messages[index].log_time <= c.message_end_time) {
      ++index;
      ++in_chunk;
    }
    if (c.chunk_start_offset + c.chunk_length <= cut) count += in_chunk;
  }
  return count;
}

class Salvage : public GoodFileTest {
 protected:
  void SetUp() override { write_good_file(8192, 150, 3000, 8u); }
};

TEST_P(Salvage, IntactFileIsFullySalvaged) {
  std::vector<Msg> got;
  const RecoveryReport report = scan_salvage(file_.path, [&](const MessageView& v) { got.push_back(to_msg(v)); });
  EXPECT_EQ(got, file_.messages);
  EXPECT_TRUE(report.reached_data_end);
  EXPECT_EQ(report.chunks_salvaged, summary_.chunk_indexes.size());
  EXPECT_EQ(report.messages_salvaged, file_.messages.size());
}

TEST_P(Salvage, CutFilesKeepEveryCompleteChunk) {
  const auto path = dir_ / "cut.mcap";
  const uint64_t data_end = summary_.chunk_indexes.back().chunk_start_offset;  // inside the data section
  std::vector<uint64_t> cuts;
  for (uint64_t cut = 8; cut < bytes_.size(); cut += 211) cuts.push_back(cut);
  for (size_t n : {1, 8, 37, 100, 500}) cuts.push_back(bytes_.size() - n);  // "last N bytes" removed
  cuts.push_back(data_end);
  for (uint64_t cut : cuts) {
    save(path, std::vector<std::byte>(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(cut)));
    std::vector<Msg> got;
    const RecoveryReport report = scan_salvage(path, [&](const MessageView& v) { got.push_back(to_msg(v)); });
    const size_t expected = messages_in_complete_chunks(summary_, file_, cut);
    ASSERT_EQ(got.size(), expected) << "cut at " << cut << ", stopped: " << report.stop_reason;
    for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], file_.messages[i]) << "cut at " << cut;
    EXPECT_EQ(report.messages_salvaged, expected);
    EXPECT_LE(report.stop_offset, cut);
    EXPECT_EQ(report.file_size, cut);
  }
}

TEST_P(Salvage, RecoverWritesAValidIndexedFile) {
  // Cut in the middle of the data section: no DataEnd, summary or footer survive.
  const auto& middle = summary_.chunk_indexes.at(summary_.chunk_indexes.size() / 2);
  const uint64_t cut = middle.chunk_start_offset + middle.chunk_length / 2;
  save(dir_ / "cut.mcap", std::vector<std::byte>(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(cut)));
  Reader broken;
  EXPECT_THROW(broken.open(dir_ / "cut.mcap"), FormatError);

  const RecoveryReport report = recover(dir_ / "cut.mcap", dir_ / "fixed.mcap");
  EXPECT_EQ(report.stop_offset, middle.chunk_start_offset);
  EXPECT_NE(report.stop_reason.find("offset " + std::to_string(middle.chunk_start_offset)), std::string::npos)
      << report.stop_reason;
  EXPECT_EQ(report.chunks_salvaged, summary_.chunk_indexes.size() / 2);

  Summary fixed;
  const std::vector<Msg> got = read_all(dir_ / "fixed.mcap", &fixed);
  const size_t expected = messages_in_complete_chunks(summary_, file_, cut);
  ASSERT_EQ(got.size(), expected);
  ASSERT_GT(expected, 0u);
  for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], file_.messages[i]);
  EXPECT_TRUE(fixed.has_summary);
  EXPECT_EQ(fixed.statistics.message_count, expected);
  EXPECT_EQ(fixed.channels, summary_.channels);
  EXPECT_EQ(fixed.schemas, summary_.schemas);
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, Salvage,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4),
                         [](const auto& info) {
                           return std::string(info.param == Compression::None ? "None"
                                              : info.param == Compression::Zstd ? "Zstd" : "Lz4");
                         });

TEST(SalvageMetadata, IntactFileDeliversEveryRecord) {
  TempDir dir;
  const MetadataFile mf = write_metadata_file(dir / "meta.mcap", Compression::Zstd);
  std::vector<Metadata> got;
  size_t messages = 0;
  const RecoveryReport report = scan_salvage(
      mf.file.path, [&](const MessageView&) { ++messages; }, [&](const Metadata& m) { got.push_back(m); });
  EXPECT_EQ(got, mf.records);
  EXPECT_EQ(report.metadata_salvaged, mf.records.size());
  EXPECT_EQ(messages, mf.file.messages.size());
  EXPECT_TRUE(report.reached_data_end);
  // Without a metadata callback salvage still steps over the records.
  EXPECT_EQ(scan_salvage(mf.file.path, [](const MessageView&) {}).messages_salvaged, mf.file.messages.size());
}

// A writer killed after some Metadata records: they are as salvageable as the chunks before the
// cut, and recover() carries them into the new file's data section and summary index.
TEST(SalvageMetadata, CutFileKeepsTheRecordsBeforeTheCutAndRecoverCopiesThem) {
  TempDir dir;
  const MetadataFile mf = write_metadata_file(dir / "meta.mcap", Compression::Lz4);
  const std::vector<std::byte> bytes = load(mf.file.path);
  Summary summary;
  read_all(mf.file.path, &summary);
  const MetadataIndex& second = summary.metadata_indexes.at(1);
  // Just past the second record: chunks follow it, so the cut lands inside the data section.
  const uint64_t cut = second.offset + second.length + 5;
  ASSERT_LT(cut, summary.metadata_indexes.at(2).offset);
  save(dir / "cut.mcap",
       std::vector<std::byte>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut)));

  std::vector<Metadata> got;
  const RecoveryReport report = scan_salvage(
      dir / "cut.mcap", [](const MessageView&) {}, [&](const Metadata& m) { got.push_back(m); });
  EXPECT_EQ(got, std::vector<Metadata>(mf.records.begin(), mf.records.begin() + 2));
  EXPECT_EQ(report.metadata_salvaged, 2u);
  EXPECT_FALSE(report.reached_data_end);

  const RecoveryReport recovered = recover(dir / "cut.mcap", dir / "fixed.mcap");
  EXPECT_EQ(recovered.metadata_salvaged, 2u);
  Reader fixed;
  fixed.open(dir / "fixed.mcap");
  EXPECT_TRUE(fixed.summary().has_summary);
  EXPECT_EQ(fixed.metadata_records(), got);
  EXPECT_EQ(fixed.summary().metadata_indexes.size(), 2u);
  EXPECT_EQ(fixed.summary().statistics.metadata_count, 2u);
  EXPECT_EQ(fixed.metadata().count("passiflight.gaps"), 0u) << "written after the cut";
}

TEST(SalvageKill, SigkilledWriterLeavesCompletedChunksReadable) {
  TempDir dir;
  const auto path = dir / "killed.mcap";
  constexpr uint64_t kChunkSize = 4096;
  constexpr int kMessages = 100;
  constexpr size_t kPayload = 300;
  // Message record = 9 prefix + 22 fixed fields + payload; a chunk flushes once it reaches
  // kChunkSize, so the messages after the last flush are the ones the kill loses.
  constexpr size_t kRecord = 9 + 22 + kPayload;
  constexpr size_t kPerChunk = (kChunkSize + kRecord - 1) / kRecord;
  constexpr size_t kExpected = (kMessages / kPerChunk) * kPerChunk;

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    Writer w;
    WriterOptions options;
    options.chunk_size = kChunkSize;
    w.open(path, options);
    const uint16_t ch = w.add_channel(w.add_schema("S", "omgidl", "struct S {};"), "/s", "cdr");
    std::vector<std::byte> payload(kPayload, std::byte{0x5A});
    for (int i = 0; i < kMessages; ++i) w.write(ch, i, 1000 + i, 1000 + i, payload.data(), payload.size());
    ::kill(::getpid(), SIGKILL);
    ::_exit(3);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_EQ(WTERMSIG(status), SIGKILL);

  Reader r;
  EXPECT_THROW(r.open(path), FormatError);
  uint32_t next = 0;
  const RecoveryReport report = scan_salvage(path, [&](const MessageView& v) { EXPECT_EQ(v.sequence, next++); });
  EXPECT_EQ(report.messages_salvaged, kExpected);
  EXPECT_EQ(report.schemas_salvaged, 1u);
  EXPECT_EQ(report.channels_salvaged, 1u);
  EXPECT_FALSE(report.reached_data_end);
  EXPECT_EQ(report.stop_reason, "end of file reached");

  recover(path, dir / "fixed.mcap");
  Summary fixed;
  EXPECT_EQ(read_all(dir / "fixed.mcap", &fixed).size(), kExpected);
  EXPECT_EQ(fixed.statistics.message_count, kExpected);
}

}  // namespace
}  // namespace pf::mcap::test
