#include "bag_play/play_command.hpp"

#include <spdlog/spdlog.h>

#include <memory>

#include "bag_play/play_options.hpp"
#include "dds/app.hpp"

namespace pf::bag {

void add_play_command(CLI::App& app) {
  auto options = std::make_shared<PlayOptions>();
  auto log_level = std::make_shared<std::string>("warn");
  CLI::App* play =
      app.add_subcommand("play", "Re-publish an MCAP recording's CDR messages on their DDS topics");
  play->add_option("file", options->file, "MCAP file (e.g. RUN_DIR/recording.mcap)")
      ->required()
      ->check(CLI::ExistingFile);
  play->add_option("--rate", options->rate, "Playback speed factor: 2 plays twice as fast (default 1)")
      ->check(CLI::PositiveNumber);
  play->add_option("--topics", options->topics_regex,
                   "Only topics matching this ECMAScript regex (whole name)");
  play->add_option("--start-offset", options->start_offset_s, "Skip this many seconds of log time [s]")
      ->check(CLI::NonNegativeNumber);
  play->add_flag("--loop", options->loop, "Start over at the end until interrupted");
  play->add_option("--domain", options->domain, "DDS domain (0..232)")->check(CLI::Range(0, 232));
  play->add_option_function<std::uint32_t>(
      "--vehicle", [options](const std::uint32_t& id) { options->vehicle = id; },
      "Rewrite vehicle_id of every sample to ID (lockstep: vehicle of the clock samples, default 1)");
  play->add_flag(
      "--lockstep-controller", options->lockstep_controller,
      "Feed a recorded lockstep flight to a running pf-controller (--clock lockstep) step by step");
  play->add_option("--commands-out", options->commands_out,
                   "--lockstep-controller: write the controller's commands here (logger CSV format)");
  play->add_option("--step-timeout", options->step_timeout_s,
                   "--lockstep-controller: give up after S s without answer")
      ->check(CLI::PositiveNumber);
  play->add_option("--match-timeout", options->match_timeout_s,
                   "Wait S s for the controller (--lockstep-controller) or readers (--wait-readers)")
      ->check(CLI::PositiveNumber);
  play->add_option("--wait-readers", options->wait_readers,
                   "Before playing, wait (up to --match-timeout) for N readers on every played topic");
  play->add_flag("--quiet", options->quiet, "No progress line on stderr");
  play->add_option("--log-level", *log_level, "trace|debug|info|warn|error");
  pf::dds::add_security_options(*play);
  play->callback([options, log_level] {
    const int rc = pf::dds::guarded_main("pf-bag play", [&] {
      pf::dds::setup_logging("pf-bag play", *log_level);
      if (options->lockstep_controller) {
        const auto steps = play_lockstep_controller(*options);
        spdlog::info("lockstep replay: {} steps answered", steps);
      } else {
        const auto stats = play_timed(*options);
        spdlog::info("played {} messages over {:.3f} s of log time", stats.messages, stats.log_span_s);
      }
      return pf::dds::StopSignal::requested() ? 130 : 0;
    });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace pf::bag
