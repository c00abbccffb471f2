// Real-time play: each message goes out when (its log_time - first log_time) / rate has passed
// on the steady clock since play began. No waiting for readers: like a live system, whoever is
// there when the sample goes out gets it (TRANSIENT_LOCAL topics still serve late joiners).
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <regex>
#include <stdexcept>
#include <vector>

#include "bag_play/play_options.hpp"
#include "bag_play/recorded_channels.hpp"
#include "dds/participant.hpp"
#include "dds/raw_publisher.hpp"
#include "dds/stop_signal.hpp"
#include "mcap/reader.hpp"

namespace pf::bag {

namespace {

struct StopPlaying {};

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled) {}
  void update(double log_s, double total_s, std::uint64_t sent, bool force = false) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    std::fprintf(stderr, "\r[play] %8.2f / %.2f s  %llu messages", log_s, total_s,
                 static_cast<unsigned long long>(sent));
    std::fflush(stderr);
    shown_ = true;
  }
  ~ProgressLine() {
    if (shown_) std::fputc('\n', stderr);
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

PlayStats play_timed(const PlayOptions& options) {
  if (!(options.rate > 0.0))
    throw std::runtime_error("--rate must be > 0, got " + std::to_string(options.rate));
  if (options.start_offset_s < 0.0) throw std::runtime_error("--start-offset must be >= 0");
  pf::mcap::Reader reader;
  open_recording(reader, options.file);
  const auto channels = recorded_channels(options.file, reader.summary());
  std::regex selector;
  try {
    selector = std::regex(options.topics_regex.empty() ? std::string(".*") : options.topics_regex);
  } catch (const std::regex_error& e) {
    throw std::runtime_error("--topics '" + options.topics_regex +
                             "': invalid regular expression: " + e.what());
  }

  pf::dds::Participant participant(options.domain, "pf-bag-play",
                                   pf::dds::participant_profile_for(pf::dds::QosSet::Realtime));
  std::map<std::uint16_t, pf::dds::RawWriter*> writers;
  pf::dds::RawPublisher publisher(participant);
  std::map<std::string, pf::dds::RawWriter*> by_topic;
  for (const auto& [id, channel] : channels) {
    if (!std::regex_match(channel.topic, selector)) continue;
    auto& slot = by_topic[channel.topic];
    if (slot == nullptr) slot = &publisher.add_writer(channel.topic, channel.type_name);
    writers[id] = slot;
    // Played as recorded, bytes untouched: a reader of this build's type may not take them.
    if (!channel.same_type_as_this_build())
      spdlog::warn(
          "{}: {} was recorded with an IDL other than this build's ({}): readers of this build may "
          "drop its samples",
          options.file.string(), channel.topic, channel.type_change());
  }
  if (writers.empty())
    throw std::runtime_error(options.file.string() + ": no channel matches --topics '" +
                             options.topics_regex + "'");

  if (options.wait_readers > 0) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(options.match_timeout_s);
    for (const auto& [topic, writer] : by_topic) {
      while (writer->matched() < options.wait_readers) {
        if (pf::dds::StopSignal::wait_for(std::chrono::milliseconds(20))) return {};
        if (std::chrono::steady_clock::now() > deadline) {
          throw std::runtime_error("--wait-readers: " + topic + " has " + std::to_string(writer->matched()) +
                                   " reader(s) after " + std::to_string(options.match_timeout_s) + " s");
        }
      }
    }
  }
  const auto& stats = reader.summary().statistics;
  const double total_s =
      stats.message_end_time > stats.message_start_time
          ? (stats.message_end_time - stats.message_start_time) * 1e-9 - options.start_offset_s
          : 0.0;
  const auto offset_ns = static_cast<std::uint64_t>(options.start_offset_s * 1e9);
  std::uint64_t sent = 0;
  double span_s = 0.0;
  std::vector<std::uint8_t> bytes;
  ProgressLine progress(!options.quiet);
  try {
    do {
      const auto wall_start = std::chrono::steady_clock::now();
      std::optional<std::uint64_t> first_log;
      reader.for_each_message([&](const pf::mcap::MessageView& m) {
        if (pf::dds::StopSignal::requested()) throw StopPlaying{};
        auto writer = writers.find(m.channel_id);
        if (writer == writers.end()) return;
        if (m.log_time < stats.message_start_time + offset_ns) return;
        if (!first_log) first_log = m.log_time;
        const std::uint64_t since_ns = m.log_time >= *first_log ? m.log_time - *first_log : 0;
        const auto due =
            wall_start + std::chrono::nanoseconds(static_cast<std::int64_t>(since_ns / options.rate));
        const auto now = std::chrono::steady_clock::now();
        if (due > now && pf::dds::StopSignal::wait_for(due - now)) throw StopPlaying{};
        const auto* data = reinterpret_cast<const std::uint8_t*>(m.data.data());
        bytes.assign(data, data + m.data.size());
        if (options.vehicle) rewrite_vehicle_id(bytes, *options.vehicle);
        if (!writer->second->write(bytes.data(), bytes.size())) {
          throw std::runtime_error(options.file.string() + ": DDS refused message " +
                                   std::to_string(m.sequence) + " of " + writer->second->topic() + " (" +
                                   std::to_string(bytes.size()) + " bytes)");
        }
        ++sent;
        span_s = since_ns * 1e-9;
        progress.update(since_ns * 1e-9, total_s, sent);
      });
    } while (options.loop && !pf::dds::StopSignal::requested());
  } catch (const StopPlaying&) {
  }
  progress.update(span_s, total_s, sent, true);
  // Reliable samples still in flight would die with the participant.
  for (const auto& [topic, writer] : by_topic) writer->wait_for_acks(std::chrono::seconds(2));
  return {sent, span_s};
}

}  // namespace pf::bag
