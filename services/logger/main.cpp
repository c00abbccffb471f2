// pf-logger: records the passiflight topics (one CSV file per topic plus summary.json) and
// answers the lockstep END handshake once everything of the run is on disk.
#include <spdlog/spdlog.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "dds/app.hpp"
#include "logger/csv_format.hpp"
#include "logger/mcap_sink.hpp"
#include "logger/recorder.hpp"
#include "mcap/types.hpp"

namespace {

std::string default_out_dir() {
  const char* run_dir = std::getenv("PF_RUN_DIR");
  if (run_dir != nullptr && *run_dir != '\0') return std::string(run_dir) + "/logger";
  return "./pf-logger-out";
}

// $PF_RUN_DIR/recording.mcap when launched, else beside the CSV files.
std::string default_mcap_path(const std::string& out_dir) {
  const char* run_dir = std::getenv("PF_RUN_DIR");
  if (run_dir != nullptr && *run_dir != '\0') return std::string(run_dir) + "/recording.mcap";
  return out_dir + "/recording.mcap";
}

std::string help_footer() {
  std::string reads, files;
  for (const char* topic : pf::dds::kAllTopics) {
    reads += std::string("  ") + topic + "\n";
    files += "  " + pf::logger::csv_file_name(topic) + "\n";
  }
  return "Reads (every topic unless --topics narrows it; pf/lockstep/clock always, for the END "
         "handshake):\n" +
         reads +
         "Writes in --out DIR, one CSV per recorded topic (header = IDL fields; double[3] -> "
         "_x,_y,_z; double[4] -> _w,_x,_y,_z; %.17g doubles):\n" +
         files +
         "  recording.mcap (--mcap): one omgidl schema per type (the IDL text), one cdr channel "
         "per topic with its reader QoS as metadata, log time = receive time, publish time = DDS "
         "source timestamp; the open chunk is completed before the END ack; on a clean stop metadata "
         "passiflight.gaps (per topic, samples missing from the writers' sequence numbers) and "
         "passiflight.recorder (qos: lockstep|realtime)\n"
         "  summary.json  {\"topics\": {topic: {\"count\", \"gaps\", \"file\"}}, \"duration_wall_s\"}, "
         "rewritten every 3 s and on exit\n"
         "Publishes: pf/health (node pf-logger); pf/lockstep/ack (node logger) after a lockstep "
         "END of --vehicle, and every 16 steps with the last step whose samples are all recorded "
         "(a plant with --end-ack-from logger stays within its recorder window of it).";
}

}  // namespace

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  std::string out_dir = default_out_dir();
  std::string topic_regex;
  std::string ready_topics;
  bool exit_on_end = false;
  std::string format = "both";
  std::string mcap_path;
  std::string compression = "zstd";
  std::uint64_t chunk_size = 1 << 20;

  CLI::App app{"pf-logger: records passiflight topics to CSV files and summary.json"};
  pf::dds::add_common_options(app, common);
  app.add_option("--out", out_dir, "output directory, created if missing ($PF_RUN_DIR/logger if set)")
      ->type_name("DIR")
      ->capture_default_str();
  app.add_option("--topics", topic_regex,
                 "record only topics whose name matches this regular expression (ECMAScript, "
                 "matched anywhere in the name; default: all)")
      ->type_name("REGEX");
  app.add_option("--ready-topics", ready_topics,
                 "comma-separated topics whose readers must each match a writer before pf/health "
                 "says READY (default: ready at once)")
      ->type_name("LIST");
  app.add_option("--format", format, "what to write: csv files, an mcap file, or both")
      ->check(CLI::IsMember({"csv", "mcap", "both"}))
      ->capture_default_str();
  app.add_option("--mcap", mcap_path,
                 "MCAP file (default $PF_RUN_DIR/recording.mcap, else OUT_DIR/recording.mcap)")
      ->type_name("FILE");
  app.add_option("--compression", compression, "MCAP chunk compression")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))
      ->capture_default_str();
  app.add_option("--chunk-size", chunk_size, "MCAP chunk size in bytes (uncompressed) before it is written")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 32))
      ->type_name("BYTES")
      ->capture_default_str();
  app.add_flag("--exit-on-end", exit_on_end, "exit 0 after acknowledging the lockstep END");
  unsigned wake_batch_us = 1000;
  app.add_option("--wake-batch-us", wake_batch_us,
                 "a receive thread that was idle sleeps this long before taking its next sample, so the "
                 "samples meanwhile queue up without waking it (each wake-up costs their writer, on the "
                 "control loop's CPUs); 0: take each sample at once")
      ->check(CLI::Range(0u, 100'000u))
      ->type_name("US")
      ->capture_default_str();
  std::string clock = "lockstep";
  app.add_option("--clock", clock,
                 "lockstep: reliable readers that lose nothing; realtime: readers that match the realtime "
                 "(best-effort) writers, recording what arrives and counting gaps per topic in summary.json")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.footer(help_footer());
  CLI11_PARSE(app, argc, argv);

  return pf::dds::guarded_main(pf::logger::kLoggerNodeName, [&] {
    pf::dds::setup_logging(pf::logger::kLoggerNodeName, common.log_level);
    if (!common.config_path.empty())
      spdlog::debug("--config {}: pf-logger has no settings there", common.config_path);

    pf::logger::RecorderOptions options;
    options.domain = common.domain;
    options.qos = clock == "realtime" ? pf::dds::QosSet::RealtimeRecorder : pf::dds::QosSet::Lockstep;
    options.vehicle = common.vehicle;
    options.out_dir = out_dir;
    options.topic_regex = topic_regex;
    options.ready_topics = pf::logger::split_topic_list(ready_topics);
    options.write_csv = format != "mcap";
    options.wake_batch = std::chrono::microseconds(wake_batch_us);
    std::shared_ptr<pf::logger::McapRecording> mcap;
    if (format != "csv") {
      if (mcap_path.empty()) mcap_path = default_mcap_path(out_dir);
      pf::mcap::WriterOptions writer_options;
      writer_options.profile = "passiflight";
      writer_options.library = "pf-logger";
      writer_options.compression = compression == "none"  ? pf::mcap::Compression::None
                                   : compression == "lz4" ? pf::mcap::Compression::Lz4
                                                          : pf::mcap::Compression::Zstd;
      writer_options.chunk_size = chunk_size;
      mcap = std::make_shared<pf::logger::McapRecording>(mcap_path, writer_options);
      options.extra_sinks.push_back(pf::logger::mcap_sink_factory(mcap));
    }
    pf::logger::Recorder recorder(options);
    pf::dds::HealthPublisher health(recorder.participant(), common.vehicle, pf::logger::kLoggerNodeName);
    health.set(pf::msg::HEALTH_STARTING, "waiting for writers on: " + ready_topics);
    spdlog::info("recording {} topic(s) to {}", recorder.recorded_topics().size(), out_dir);

    return pf::dds::run_loop(pf::logger::kLoggerNodeName, [&] {
      bool ready = false;
      do {
        if (!ready && recorder.ready()) {
          ready = true;
          health.set(pf::msg::HEALTH_READY, "recording to " + out_dir);
        }
        if (exit_on_end && recorder.end_acked_step()) {
          // Gives reliable DDS a moment to repair a lost ack before the writer disappears.
          pf::dds::StopSignal::wait_for(std::chrono::milliseconds(500));
          break;
        }
      } while (!pf::dds::StopSignal::wait_for(std::chrono::milliseconds(100)));

      health.set(pf::msg::HEALTH_STOPPING, "shutting down");
      recorder.finish();
      if (mcap) {
        // Only a clean stop gets here, so a file without these records was not closed by us.
        mcap->write_recorder_metadata(recorder.gaps(), options.qos);
        mcap->close();
        spdlog::info("closed {}", mcap->path().string());
      }
      spdlog::info("stopped: {} samples recorded in {}", recorder.total_count(), out_dir);
      return 0;
    });
  });
}
