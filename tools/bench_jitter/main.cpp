// pf-bench-jitter: what the machine alone does to a periodic loop. It wakes every period on the
// same clock, with the same wait and the same catch-up rule (sim::PeriodicSchedule) as pf-plant's
// realtime loop, and answers each period at once, with no DDS and no other process. A wake-up a whole period
// late leaves that period unanswered when the next one is due, and sim::CommandLatency counts it just as
// pf-plant counts a missed period: so its missed periods and streaks are the floor under any flight's on this
// machine, with the same scheduling (PF_RT_FIFO_PRIORITY and PF_RT_LOCK_MEMORY, as for a service).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dds/app.hpp"
#include "sim/periodic_schedule.hpp"
#include "sim/wakeup_tally.hpp"

namespace {

using Clock = std::chrono::steady_clock;

int64_t to_ns(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

int run(double period_us, double duration_s, const std::string& json_path) {
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(period_us * 1e3));
  const auto periods = static_cast<uint64_t>(duration_s * 1e6 / period_us);
  pf::sim::WakeupTally wakes(static_cast<uint64_t>(period.count()));
  pf::sim::PeriodicSchedule schedule(period, Clock::now());
  for (uint64_t k = 0; k < periods && !pf::dds::StopSignal::requested(); ++k) {
    const auto now = Clock::now();
    wakes.woke(k, to_ns(schedule.due()), to_ns(now));
    schedule.advance(now);
    if (pf::dds::StopSignal::wait_for(schedule.due() - Clock::now())) break;
  }
  const auto s = wakes.summary();
  std::printf(
      "timer loop alone (%.0f us period, %.0f s): wake-up late p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max "
      "%.1f us; "
      "%llu missed periods (longest streak %llu) of %llu\n",
      period_us, duration_s, s.p50_us, s.p99_us, s.p999_us, s.max_us,
      static_cast<unsigned long long>(s.missed), static_cast<unsigned long long>(s.longest_missed_streak),
      static_cast<unsigned long long>(s.answered));
  std::fflush(stdout);
  if (!json_path.empty()) {
    const nlohmann::json j = {{"period_us", period_us},
                              {"duration_s", duration_s},
                              {"periods", s.answered},
                              {"missed", s.missed},
                              {"longest_missed_streak", s.longest_missed_streak},
                              {"late_p50_us", s.p50_us},
                              {"late_p99_us", s.p99_us},
                              {"late_p999_us", s.p999_us},
                              {"late_max_us", s.max_us},
                              {"overruns", schedule.overruns()}};
    std::ofstream out(json_path);
    out << j.dump() << "\n";
    if (!out) throw std::runtime_error("cannot write " + json_path);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pf-bench-jitter: a periodic loop with nothing to do but wake up, timed like pf-plant's realtime loop: "
      "how late this machine wakes it and how many periods that alone loses (the floor under a flight's "
      "missed periods). Real-time scheduling as for a service: PF_RT_FIFO_PRIORITY=N, PF_RT_LOCK_MEMORY=1"};
  double period_us = 1000.0;
  double duration_s = 60.0;
  std::string json_path;
  app.add_option("--period-us", period_us, "loop period in microseconds")->check(CLI::Range(10.0, 1e6));
  app.add_option("--duration", duration_s, "seconds to run")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "also write the result as JSON to this file");
  CLI11_PARSE(app, argc, argv);
  return pf::dds::guarded_main("pf-bench-jitter", [&] {
    pf::dds::setup_logging("pf-bench-jitter", "info");
    return run(period_us, duration_s, json_path);
  });
}
