// Test helper: writes a deterministic MCAP file with pf_mcap plus a JSON list of what it wrote,
// so an independent reader (@mcap/core) can check it.
//   pf-mcap-interop-writer <out.mcap> <none|zstd|lz4>   -> also writes <out.mcap>.expected.json
#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mcap/writer.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: pf-mcap-interop-writer <out.mcap> <none|zstd|lz4>\n";
    return 2;
  }
  const std::string out = argv[1];
  const std::string codec = argv[2];
  pf::mcap::WriterOptions options;
  if (codec == "none") options.compression = pf::mcap::Compression::None;
  else if (codec == "zstd") options.compression = pf::mcap::Compression::Zstd;
  else if (codec == "lz4") options.compression = pf::mcap::Compression::Lz4;
  else {
    std::cerr << "pf-mcap-interop-writer: unknown compression '" << codec << "' (want none, zstd or lz4)\n";
    return 2;
  }
  options.chunk_size = 16 * 1024;
  options.profile = "";

  try {
    pf::mcap::Writer w;
    w.open(out, options);
    const uint16_t pose = w.add_schema("pf::Pose", "omgidl", "struct Pose { double x; double y; };");
    const uint16_t imu = w.add_schema("pf::Imu", "omgidl", "struct Imu { double ax; };");
    const std::vector<uint16_t> channels = {
        w.add_channel(pose, "/pose", "cdr", {{"qos", "reliable"}}),
        w.add_channel(imu, "/imu", "cdr", {}),
        w.add_channel(0, "/raw", "cdr", {}),
    };
    // Plain ASCII without quotes or backslashes, so it goes into the JSON below as it is.
    const std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata = {
        {"interop.mid_run", {{"note", "written while a chunk was open"}, {"empty", ""}}},
        {"passiflight.gaps", {{"/pose", "0"}, {"/imu", "17"}, {"/raw", "0"}}},
        {"passiflight.recorder", {{"qos", "realtime"}}},
    };
    std::ofstream json(out + ".expected.json");
    json << "{\"messages\":[\n";
    const int count = 400;
    uint32_t state = 2463534242u;
    for (int i = 0; i < count; ++i) {
      const uint16_t ch = channels[static_cast<size_t>(i) % channels.size()];
      const uint32_t sequence = static_cast<uint32_t>(i / 3);
      const uint64_t log_time = 5'000'000'000ull + static_cast<uint64_t>(i) * 2'000'000ull;  // strictly increasing
      const uint64_t publish_time = log_time - 1000;
      std::vector<std::byte> data(static_cast<size_t>((i * 7919) % 10241));
      for (auto& b : data) {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        b = static_cast<std::byte>((state % 4 == 0) ? (state >> 8) & 0xFF : 0x20);
      }
      w.write(ch, sequence, log_time, publish_time, data.data(), data.size());
      // Mid-file, while a chunk is open: the record must sit between chunks, not inside one.
      if (i == 200) w.write_metadata(metadata[0].first, metadata[0].second);
      const auto crc = crc32(0, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size()));
      json << (i ? ",\n" : "") << "{\"channel\":" << ch << ",\"sequence\":" << sequence << ",\"log_time\":\"" << log_time
           << "\",\"publish_time\":\"" << publish_time << "\",\"size\":" << data.size() << ",\"crc32\":" << crc << "}";
    }
    w.write_metadata(metadata[1].first, metadata[1].second);
    w.write_metadata(metadata[2].first, metadata[2].second);
    json << "\n],\"metadata\":[";
    for (size_t m = 0; m < metadata.size(); ++m) {
      json << (m ? "," : "") << "{\"name\":\"" << metadata[m].first << "\",\"metadata\":{";
      bool first = true;
      for (const auto& [key, value] : metadata[m].second) {
        json << (first ? "" : ",") << "\"" << key << "\":\"" << value << "\"";
        first = false;
      }
      json << "}}";
    }
    json << "],\"channels\":{\"" << channels[0] << "\":\"/pose\",\"" << channels[1] << "\":\"/imu\",\""
         << channels[2] << "\":\"/raw\"},\"schema_count\":2}\n";
    w.close();
    if (!json) throw std::runtime_error("cannot write " + out + ".expected.json");
  } catch (const std::exception& e) {
    std::cerr << "pf-mcap-interop-writer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
