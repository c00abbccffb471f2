#include "mcap_test_support.hpp"

#include <unistd.h>

#include <cstring>
#include <fstream>
#include <stdexcept>

namespace pf::mcap::test {

TempDir::TempDir() {
  static int counter = 0;
  path_ = std::filesystem::temp_directory_path() /
          ("pf_mcap_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::vector<Msg> make_messages(size_t count, size_t max_size, size_t channel_count) {
  std::vector<Msg> out;
  uint32_t state = 0x12345678u;
  auto next = [&] {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state;
  };
  std::map<uint16_t, uint32_t> sequence;
  for (size_t i = 0; i < count; ++i) {
    Msg m;
    m.channel = static_cast<uint16_t>(1 + i % channel_count);
    m.sequence = sequence[m.channel]++;
    m.log_time = 1'000'000'000ull + i * 1'000'000ull;
    m.publish_time = m.log_time - 250'000ull;
    const size_t size = (i == 1) ? max_size : (i * 7919) % (max_size + 1);
    m.data.resize(size);
    for (size_t b = 0; b < size; ++b) {
      m.data[b] = (b / 64) % 2 == 0 ? static_cast<std::byte>(b & 0x0F) : static_cast<std::byte>(next() & 0xFF);
    }
    out.push_back(std::move(m));
  }
  return out;
}

WrittenFile write_file(const std::filesystem::path& path, const WriterOptions& options, size_t count,
                       size_t max_size, size_t channel_count) {
  WrittenFile f;
  f.path = path;
  f.messages = make_messages(count, max_size, channel_count);
  Writer w;
  w.open(path, options);
  const uint16_t schema = w.add_schema("pf::Telemetry", "omgidl", "struct Telemetry { double x; };");
  for (size_t c = 0; c < channel_count; ++c) {
    f.channels.push_back(w.add_channel(schema, "/topic_" + std::to_string(c), "cdr", {{"index", std::to_string(c)}}));
  }
  for (const auto& m : f.messages) {
    w.write(m.channel, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
    ++f.counts[m.channel];
  }
  w.close();
  return f;
}

MetadataFile write_metadata_file(const std::filesystem::path& path, Compression compression) {
  MetadataFile out;
  out.records = {
      {"run", {{"vehicle", "1"}, {"operator", "bench"}}},
      {"empty", {}},
      {"run", {{"vehicle", "2"}, {"note", "a=b; c,d \"quoted\" \xc3\xa9"}}},
      {"passiflight.gaps", {{"pf/vehicle/imu", "4"}, {"pf/sim/truth", "0"}}},
  };
  WrittenFile& f = out.file;
  f.path = path;
  f.messages = make_messages(120, 1500, 2);
  WriterOptions options;
  options.compression = compression;
  options.chunk_size = 4096;
  Writer w;
  w.open(path, options);
  const uint16_t schema = w.add_schema("pf::Telemetry", "omgidl", "struct Telemetry { double x; };");
  for (size_t c = 0; c < 2; ++c)
    f.channels.push_back(w.add_channel(schema, "/topic_" + std::to_string(c), "cdr"));
  for (size_t i = 0; i < f.messages.size(); ++i) {
    const Msg& m = f.messages[i];
    w.write(m.channel, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
    ++f.counts[m.channel];
    if (i == 0) w.write_metadata(out.records[0].name, out.records[0].metadata);
    if (i == 60) {
      w.finish_chunk();
      w.write_metadata(out.records[1].name, out.records[1].metadata);
    }
  }
  w.write_metadata(out.records[2].name, out.records[2].metadata);
  w.write_metadata(out.records[3].name, out.records[3].metadata);
  w.close();
  return out;
}

std::vector<std::byte> load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(raw.size());
  std::memcpy(out.data(), raw.data(), raw.size());
  return out;
}

void save(const std::filesystem::path& path, const std::vector<std::byte>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

Msg to_msg(const MessageView& v) {
  return Msg{v.channel_id, v.sequence, v.log_time, v.publish_time, std::vector<std::byte>(v.data.begin(), v.data.end())};
}

std::vector<Msg> read_all(const std::filesystem::path& path, Summary* summary_out) {
  Reader r;
  r.open(path);
  std::vector<Msg> out;
  r.for_each_message([&](const MessageView& v) { out.push_back(to_msg(v)); });
  if (summary_out) *summary_out = r.summary();
  return out;
}

void GoodFileTest::write_good_file(size_t chunk_size, size_t count, size_t max_size, size_t min_chunks) {
  WriterOptions options;
  options.compression = GetParam();
  options.chunk_size = chunk_size;
  file_ = write_file(dir_ / "good.mcap", options, count, max_size, 3);
  bytes_ = load(file_.path);
  Reader r;
  r.open(file_.path);
  summary_ = r.summary();
  ASSERT_GT(summary_.chunk_indexes.size(), min_chunks);
}

}  // namespace pf::mcap::test
