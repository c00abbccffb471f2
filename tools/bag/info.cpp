#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <system_error>

#include "bag_commands.hpp"
#include "logger/mcap_sink.hpp"
#include "mcap/omgidl_evolution.hpp"
#include "mcap/reader.hpp"

namespace pf::bag {

namespace {

struct TopicStats {
  std::string type;
  std::string idl;  // how its type compares with this build's: see idl_relation
  std::uint64_t count = 0;
  std::optional<std::uint64_t> gaps;  // only from pf-logger's passiflight.gaps record
};

// What pf-logger writes when it stops cleanly (logger/mcap_sink.hpp). A file it did not close
// (killed, or recorded before the records existed) has none of it, and that is what gets shown:
// an absent count is never reported as 0.
struct RecorderMetadata {
  bool has_gaps = false;
  std::map<std::string, std::uint64_t> gaps;  // topic -> samples missing
  std::string qos;                            // empty: not recorded
};

// "same"; "appended: a, b" (this build has gained members a and b at the type's end since: its
// tools read them as 0); "differs" (they do not decode it); "unknown" (no IDL text recorded, or
// a type this build has not).
std::string idl_relation(const mcap::Summary& summary, std::uint16_t schema_id, const std::string& this_idl) {
  const auto schema = summary.schemas.find(schema_id);
  if (schema == summary.schemas.end() || schema->second.data.empty() || this_idl.empty()) return "unknown";
  if (schema->second.data == this_idl) return "same";
  if (!mcap::defines_struct(this_idl, schema->second.name)) return "unknown";
  const auto appended = logger::members_appended_since(schema->second.data, schema->second.name);
  if (!appended) return "differs";
  if (appended->empty()) return "same";
  std::string names;
  for (const auto& name : *appended) names += (names.empty() ? "" : ", ") + name;
  return "appended: " + names;
}

RecorderMetadata recorder_metadata(
    const std::map<std::string, std::map<std::string, std::string>>& metadata) {
  RecorderMetadata out;
  if (const auto it = metadata.find(logger::kGapsMetadataName); it != metadata.end()) {
    out.has_gaps = true;
    for (const auto& [topic, text] : it->second) {
      std::uint64_t n = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), n);
      // A value that is not a count is left out rather than guessed.
      const bool whole = error == std::errc() && end == text.data() + text.size() && !text.empty();
      if (whole) out.gaps[topic] = n;
    }
  }
  if (const auto it = metadata.find(logger::kRecorderMetadataName); it != metadata.end()) {
    if (const auto qos = it->second.find("qos"); qos != it->second.end()) out.qos = qos->second;
  }
  return out;
}

std::string utc_text(std::uint64_t ns) {
  const std::time_t seconds = static_cast<std::time_t>(ns / 1'000'000'000ull);
  std::tm tm{};
  ::gmtime_r(&seconds, &tm);
  char text[64];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%09lluZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<unsigned long long>(ns % 1'000'000'000ull));
  return text;
}

// True when the file ends with the MCAP magic, i.e. the writer got to close() at some point.
bool ends_with_magic(const std::filesystem::path& file) {
  static const unsigned char magic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (f == nullptr) return false;
  unsigned char tail[8] = {};
  const bool ok = std::fseek(f, -8, SEEK_END) == 0 && std::fread(tail, 1, 8, f) == 8;
  std::fclose(f);
  return ok && std::equal(std::begin(tail), std::end(tail), std::begin(magic));
}

void print_summary(const std::filesystem::path& file, const mcap::Reader& reader, std::uint64_t file_size,
                   bool json, std::ostream& out, const mcap::RecoveryReport* salvage) {
  const mcap::Summary& summary = reader.summary();
  const RecorderMetadata recorder = recorder_metadata(reader.metadata());
  const auto& stats = summary.statistics;
  std::map<std::string, TopicStats> topics;
  std::string this_idl;
  try {
    this_idl = logger::passiflight_idl_text();
  } catch (const std::exception&) {
  }
  for (const auto& [id, channel] : summary.channels) {
    auto& t = topics[channel.topic];
    const auto schema = summary.schemas.find(channel.schema_id);
    t.type = schema == summary.schemas.end() ? "" : schema->second.name;
    t.idl = idl_relation(summary, channel.schema_id, this_idl);
    const auto n = stats.channel_message_counts.find(id);
    t.count += n == stats.channel_message_counts.end() ? 0 : n->second;
    if (const auto g = recorder.gaps.find(channel.topic); g != recorder.gaps.end()) t.gaps = g->second;
  }
  std::uint64_t total_gaps = 0;
  for (const auto& [topic, n] : recorder.gaps) total_gaps += n;
  std::map<std::string, std::uint64_t> compressions;
  for (const auto& chunk : summary.chunk_indexes)
    ++compressions[chunk.compression.empty() ? "none" : chunk.compression];
  const double duration_s =
      stats.message_count == 0
          ? 0.0
          : static_cast<double>(stats.message_end_time - stats.message_start_time) * 1e-9;

  if (json) {
    nlohmann::json j;
    j["file"] = file.string();
    j["size_bytes"] = file_size;
    j["messages"] = stats.message_count;
    j["chunks"] = summary.chunk_indexes.size();
    j["start_ns"] = stats.message_start_time;
    j["end_ns"] = stats.message_end_time;
    j["duration_s"] = duration_s;
    j["compression"] = compressions;
    j["salvaged"] = salvage != nullptr;
    if (salvage != nullptr) {
      j["salvage"] = {{"chunks", salvage->chunks_salvaged},
                      {"messages", salvage->messages_salvaged},
                      {"stop_offset", salvage->stop_offset},
                      {"stop_reason", salvage->stop_reason}};
    }
    j["gaps_recorded"] = recorder.has_gaps;
    if (!recorder.qos.empty()) j["recorder"] = {{"qos", recorder.qos}};
    for (const auto& [topic, t] : topics) {
      j["topics"][topic] = {{"type", t.type},
                            {"count", t.count},
                            {"rate_hz", duration_s > 0 ? static_cast<double>(t.count) / duration_s : 0.0}};
      if (t.gaps) j["topics"][topic]["gaps"] = *t.gaps;
      j["topics"][topic]["idl"] = t.idl;
    }
    out << j.dump() << '\n';
    return;
  }
  char line[512];
  out << "file:        " << file.string() << '\n';
  out << "size:        " << file_size << " bytes\n";
  std::string compression_text;
  for (const auto& [name, n] : compressions) {
    compression_text += (compression_text.empty() ? "" : ", ") + name + " (" + std::to_string(n) + " chunks)";
  }
  out << "compression: " << (compression_text.empty() ? "no chunks" : compression_text) << '\n';
  std::snprintf(line, sizeof line, "duration:    %.3f s\n", duration_s);
  out << line;
  if (stats.message_count > 0) {
    out << "start:       " << utc_text(stats.message_start_time) << " (" << stats.message_start_time
        << " ns)\n";
    out << "end:         " << utc_text(stats.message_end_time) << " (" << stats.message_end_time << " ns)\n";
  }
  out << "messages:    " << stats.message_count << '\n';
  if (!recorder.qos.empty()) out << "recorder:    " << recorder.qos << " QoS\n";
  if (recorder.has_gaps) {
    out << "gaps:        " << total_gaps << " samples missing from the writers' sequence numbers\n";
  } else if (salvage != nullptr) {
    out << "gaps:        not recorded (file not closed by pf-logger)\n";
  } else {
    out << "gaps:        not recorded (no passiflight.gaps metadata: an older pf-logger or another "
           "writer)\n";
  }
  out << "topics:\n";
  for (const auto& [topic, t] : topics) {
    std::snprintf(line, sizeof line, "  %-22s %-26s %10llu msgs %10.2f Hz", topic.c_str(), t.type.c_str(),
                  static_cast<unsigned long long>(t.count),
                  duration_s > 0 ? static_cast<double>(t.count) / duration_s : 0.0);
    out << line;
    if (recorder.has_gaps) {
      const std::string gaps = t.gaps ? std::to_string(*t.gaps) : "-";
      std::snprintf(line, sizeof line, " %8s gaps", gaps.c_str());
      out << line;
    }
    out << '\n';
  }
  // Only what this build reads differently from how it was recorded.
  std::string idl_text;
  for (const auto& [topic, t] : topics) {
    if (t.idl.rfind("appended: ", 0) == 0) {
      idl_text += "  " + topic + ": " + t.type + " has gained " + t.idl.substr(10) + " since; read as 0\n";
    } else if (t.idl == "differs") {
      idl_text += "  " + topic + ": " + t.type + " differs from this build's; its tools do not decode it\n";
    }
  }
  if (!idl_text.empty()) out << "idl:         recorded with an IDL other than this build's\n" << idl_text;
}

std::filesystem::path temporary_path() {
  std::string pattern = (std::filesystem::temp_directory_path() / "pf-bag-salvage-XXXXXX").string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    throw std::runtime_error("cannot create a temporary file in " +
                             std::filesystem::temp_directory_path().string());
  ::close(fd);
  return pattern;
}

}  // namespace

int run_info(const std::filesystem::path& file, bool json, std::ostream& out) {
  std::error_code error;
  const auto file_size = std::filesystem::file_size(file, error);
  if (error) {
    std::cerr << "pf-bag info: " << file.string() << ": " << error.message() << '\n';
    return 1;
  }
  try {
    mcap::Reader reader;
    reader.open(file);
    // Reading every chunk is what checks their CRCs; a recording of a flight is small enough.
    reader.for_each_message([](const mcap::MessageView&) {});
    print_summary(file, reader, file_size, json, out, nullptr);
    return 0;
  } catch (const mcap::FormatError& e) {
    if (ends_with_magic(file)) {
      std::cerr << "pf-bag info: " << file.string() << ": corrupted: " << e.what() << '\n';
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "pf-bag info: " << file.string() << ": " << e.what() << '\n';
    return 1;
  }
  // No closing magic: the writer never finished (crash, kill, full disk). Salvage what is there.
  std::filesystem::path rebuilt;
  try {
    rebuilt = temporary_path();
    const auto report = mcap::recover(file, rebuilt);
    mcap::Reader reader;
    reader.open(rebuilt);
    std::cerr << "pf-bag info: warning: " << file.string()
              << " has no summary/footer (writer did not finish); salvaged " << report.chunks_salvaged
              << " chunks, " << report.messages_salvaged << " messages; scan stopped at offset "
              << report.stop_offset << ": " << report.stop_reason << '\n';
    print_summary(file, reader, file_size, json, out, &report);
    std::filesystem::remove(rebuilt, error);
    return 0;
  } catch (const std::exception& e) {
    if (!rebuilt.empty()) std::filesystem::remove(rebuilt, error);
    std::cerr << "pf-bag info: " << file.string() << ": " << e.what() << '\n';
    return 1;
  }
}

int run_recover(const std::filesystem::path& in, const std::filesystem::path& out_file, std::ostream& out) {
  try {
    const auto report = mcap::recover(in, out_file);
    out << "recovered " << report.messages_salvaged << " messages in " << report.chunks_salvaged
        << " chunks (" << report.channels_salvaged << " channels, " << report.schemas_salvaged
        << " schemas) from " << in.string() << " into " << out_file.string() << "; scan stopped at offset "
        << report.stop_offset << " of " << report.file_size
        << (report.stop_reason.empty() ? "" : ": " + report.stop_reason) << '\n';
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pf-bag recover: " << in.string() << ": " << e.what() << '\n';
    return 1;
  }
}

}  // namespace pf::bag
