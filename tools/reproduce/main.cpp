// pf-reproduce: the paper's Section 5 scenario in one process (no DDS), to check the law and the
// plant against the paper and to be the reference the distributed stack must match.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <numbers>
#include <optional>
#include <unistd.h>

#include "config/yaml_config.hpp"
#include "plot/flight_plots.hpp"
#include "sim/closed_loop.hpp"
#include "sim/flight_csv.hpp"
#include "tools/reproduce/reproduce_report.hpp"

namespace {

Eigen::Quaterniond from_rpy_deg(const std::vector<double>& rpy) {
  const double k = std::numbers::pi / 180.0;
  return Eigen::AngleAxisd(rpy[2] * k, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1] * k, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy[0] * k, Eigen::Vector3d::UnitX());
}

int run(int argc, char** argv) {
  CLI::App app{
      "Runs the Section 5 scenario of Guerrero-Sanchez et al. (2017) in one process: the PBC law, the\n"
      "AR.Drone 2 plant (RK4), the sampled-data loop with zero-order hold and the paper's noise model.\n"
      "Prints IAE per axis against the true and the measured position beside the paper's Table 2.\n"
      "Exit status: 0 ok, 1 bad input, 3 the closed loop diverged.",
      "pf-reproduce"};
  std::string profile_name = "paper", noise_name = "none", mission_name = "square", csv_path, plots_dir;
  std::optional<double> attitude_rate, position_rate, duration;
  int seeds = 1;
  uint64_t first_seed = 1;
  uint32_t substeps = 1;
  std::vector<double> initial_rpy{0.0, 0.0, 0.0};
  bool json = false;
  app.add_option("--profile", profile_name, "Controller profile: paper, lab or a YAML file")->capture_default_str();
  app.add_option("--attitude-rate", attitude_rate, "Attitude-loop (and plant step) rate [Hz]; default: the profile's");
  app.add_option("--position-rate", position_rate, "Position-loop rate [Hz]; default: the profile's");
  app.add_option("--noise", noise_name, "Measurement noise: none or paper")->check(CLI::IsMember({"none", "paper"}))->capture_default_str();
  app.add_option("--seeds", seeds, "Number of noise seeds to average over")->check(CLI::Range(1, 10000))->capture_default_str();
  app.add_option("--seed", first_seed, "First seed")->capture_default_str();
  app.add_option("--duration", duration, "Flight duration [s]; default: the mission's (25 s)")->check(CLI::Range(0.001, 86400.0));
  app.add_option("--mission", mission_name, "Mission: square or a YAML file")->capture_default_str();
  app.add_option("--initial-rpy", initial_rpy, "Initial roll,pitch,yaw [deg] (ZYX)")->delimiter(',')->expected(3);
  app.add_option("--plant-substeps", substeps, "RK4 steps per attitude period")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--csv", csv_path, "Write the first seed's per-step data to this CSV file");
  app.add_option("--plots", plots_dir, "Write the paper's Figures 3-6 as PNG files into this directory");
  app.add_flag("--json", json, "Print one JSON object as the last line of stdout");
  CLI11_PARSE(app, argc, argv);

  pf::sim::ClosedLoopConfig config;
  config.profile = pf::control::load_profile(profile_name);
  const pf::mission::Mission mission = pf::mission::load_mission(mission_name);
  const double att_hz = attitude_rate.value_or(config.profile.attitude_rate_hz);
  const double pos_hz = position_rate.value_or(config.profile.position_rate_hz);
  config.timing = pf::sim::LoopTiming::from_rates(att_hz, pos_hz, substeps);
  config.noise = pf::sim::noise_by_name(noise_name);
  config.duration_s = duration.value_or(mission.duration_s);
  config.initial.orientation = from_rpy_deg(initial_rpy);

  if (!plots_dir.empty() && csv_path.empty()) {
    std::filesystem::create_directories(plots_dir);
    csv_path = (std::filesystem::path(plots_dir) / "flight.csv").string();
  }
  const bool show_progress = seeds > 1 && isatty(STDERR_FILENO);
  std::vector<pf::sim::ClosedLoopResult> runs;
  std::vector<uint64_t> seed_list;
  for (int i = 0; i < seeds; ++i) {
    config.seed = first_seed + static_cast<uint64_t>(i);
    std::optional<pf::sim::FlightCsvWriter> csv;
    if (i == 0 && !csv_path.empty()) csv.emplace(csv_path);
    if (show_progress) std::fprintf(stderr, "\rpf-reproduce: seed %d/%d", i + 1, seeds);
    runs.push_back(pf::sim::run_closed_loop(config, mission, [&](const pf::sim::StepRecord& r) {
      if (csv) csv->write(r);
    }));
    seed_list.push_back(config.seed);
    if (runs.back().diverged) break;
  }
  if (show_progress) std::fprintf(stderr, "\n");

  const pf::reproduce::RunDescription description{config.profile.name, att_hz, pos_hz, noise_name, config.duration_s};
  const auto stats = pf::reproduce::aggregate(runs, seed_list);
  if (stats.diverged) {
    std::cout << "pf-reproduce: the closed loop DIVERGED (" << stats.divergence << "); profile " << config.profile.name
              << " at attitude " << att_hz << " Hz / position " << pos_hz << " Hz\n";
  } else {
    std::cout << pf::reproduce::format_table(description, stats);
    if (!plots_dir.empty()) {
      const auto title = fmt::format("{} profile, {}/{} Hz, noise {}", config.profile.name, att_hz, pos_hz, noise_name);
      for (const auto& f : pf::plot::write_flight_plots(csv_path, plots_dir, {title})) std::cout << "  wrote " << f.string() << "\n";
    }
  }
  if (json) std::cout << pf::reproduce::to_json(description, stats).dump() << std::endl;
  return stats.diverged ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "pf-reproduce: error: " << e.what() << std::endl;
    return 1;
  }
}
