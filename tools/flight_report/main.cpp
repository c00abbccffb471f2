// pf-flight-report: the IAE table, JSON and figures of a recorded flight (pf-logger's output),
// in the same form as pf-reproduce prints for an in-process run.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <optional>

#include "plot/flight_plots.hpp"
#include "sim/flight_csv.hpp"
#include "tools/flight_report/flight_log.hpp"
#include "tools/reproduce/reproduce_report.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Reads a flight recorded by pf-logger and prints the IAE table (true and measured position,\n"
               "beside the paper's Table 2); --json prints the same JSON object as pf-reproduce --json.",
               "pf-flight-report"};
  std::string dir, plots, csv, profile = "?", noise = "?";
  uint32_t vehicle = 1;
  uint64_t seed = 1;
  bool json = false;
  app.add_option("LOG_DIR", dir, "Directory written by pf-logger")->required()->check(CLI::ExistingDirectory);
  app.add_option("--vehicle", vehicle, "Vehicle id")->capture_default_str();
  app.add_option("--profile", profile, "Profile name, for the report");
  app.add_option("--noise", noise, "Noise model name, for the report");
  app.add_option("--seed", seed, "Seed, for the report");
  app.add_option("--plots", plots, "Write Figures 3-6 (PNG) into this directory");
  app.add_option("--csv", csv, "Write the per-step flight table to this CSV file");
  app.add_flag("--json", json, "Print one JSON object as the last line of stdout");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto log = pf::report::load_csv_log(dir, vehicle);
    if (!plots.empty() && csv.empty()) {
      std::filesystem::create_directories(plots);
      csv = (std::filesystem::path(plots) / "flight.csv").string();
    }
    std::optional<pf::sim::FlightCsvWriter> writer;
    if (!csv.empty()) writer.emplace(csv);
    const auto analysis = pf::report::analyse(log, [&](const pf::sim::StepRecord& r) {
      if (writer) writer->write(r);
    });
    writer.reset();
    pf::sim::ClosedLoopResult run;
    run.steps = analysis.steps;
    run.summary = analysis.summary;
    const auto stats = pf::reproduce::aggregate({run}, {seed});
    const double att_hz = 1e9 / static_cast<double>(analysis.timing.attitude_period_ns);
    const pf::reproduce::RunDescription description{profile, att_hz, att_hz / analysis.timing.position_divider, noise,
                                                    analysis.timing.time_s(analysis.steps)};
    std::cout << pf::reproduce::format_table(description, stats);
    if (!plots.empty()) {
      const auto title = fmt::format("{} profile, distributed, {}/{} Hz, noise {}", profile, att_hz, description.position_rate_hz, noise);
      for (const auto& f : pf::plot::write_flight_plots(csv, plots, {title})) std::cout << "  wrote " << f.string() << "\n";
    }
    if (json) std::cout << pf::reproduce::to_json(description, stats).dump() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pf-flight-report: error: " << e.what() << std::endl;
    return 1;
  }
}
