// pf-plant: the simulated vehicle. Integrates the rigid-body dynamics (RK4), publishes what a
// drone bridge publishes (IMU) plus the truth, applies the latest actuator command.

#include <CLI/CLI.hpp>
#include <optional>
#include <sstream>

#include "control/pbc_config.hpp"
#include "dds/app.hpp"
#include "plant/plant_node.hpp"

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  CLI::App app{
      "pf-plant: simulated quadrotor (AR.Drone 2 parameters, RK4, zero-order hold on commands).\n"
      "  reads:  pf/vehicle/command (ActuatorCommand), pf/vehicle/control (ARM/DISARM/KILL), "
      "pf/lockstep/ack,\n"
      "          pf/health\n"
      "  writes: pf/vehicle/imu (ImuState), pf/vehicle/status, pf/sim/truth (SimTruth), pf/lockstep/clock,\n"
      "          pf/lockstep/truth (the truth of the steps a lockstep sensor answers), pf/health\n"
      "Commands pass the vehicle base's checks (finite, armed, fresh, within limits); commands stale\n"
      "longer than safety.command_timeout_s cut the motors, longer than disarm_after_stale_s disarm.\n"
      "The vehicle rests on the ground (z = 0) until thrust exceeds its weight.\n"
      "In lockstep mode it is the clock: a step advances only after the sensors acknowledged it and\n"
      "the controller answered it, and it arms itself at the first ready command (lockstep.arm_at_start).\n"
      "In realtime mode it steps on the wall clock and never waits (but for --wait-for at the start);\n"
      "arm it with pf-vehicle-ctl arm.",
      "pf-plant"};
  pf::dds::add_common_options(app, common);
  std::string clock, profile, noise, wait_for, end_ack_from, fault, lookahead, sensors;
  std::optional<double> duration, attitude_rate;
  std::optional<uint64_t> seed;
  app.add_option("--clock", clock, "lockstep | realtime (overrides the config)");
  app.add_option("--profile", profile,
                 "Controller profile whose rates the plant steps at (paper, lab, FILE)");
  app.add_option("--attitude-rate", attitude_rate, "Step rate [Hz] (overrides the profile)");
  app.add_option("--noise", noise, "IMU noise: none | paper")->check(CLI::IsMember({"none", "paper"}));
  app.add_option("--seed", seed, "Noise seed");
  app.add_option("--duration", duration, "Simulated duration [s]; realtime: 0 = until stopped");
  app.add_option("--wait-for", wait_for,
                 "Comma-separated nodes that must be READY before t = 0. Lockstep: default\n"
                 "pf-controller,pf-mocap,pf-setpoint. Realtime: none unless given; given (e.g. pf-logger),\n"
                 "the first step waits for them, so a recorder holds the flight from its first sample");
  app.add_option(
      "--sensors", sensors,
      "Lockstep: comma-separated ack names of the sensors the clock asks (default mocap,setpoint;\n"
      "a second mocap or set-point source is one more name, e.g. mocap,mocap2,setpoint)");
  app.add_option("--end-ack-from", end_ack_from,
                 "Lockstep: comma-separated nodes that must confirm the end (e.g. logger); the run also "
                 "stays within lockstep.recorder_window_steps of their progress acks");
  app.add_option("--lookahead", lookahead,
                 "Lockstep: on = no sensing round where no sensor can publish (the default), off = one at "
                 "every step (overrides the config)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--fault", fault, "Lockstep fault injection: imu-stop@SECONDS (the IMU stream stops then)");
  CLI11_PARSE(app, argc, argv);

  return pf::dds::guarded_main("pf-plant", [&] {
    pf::dds::setup_logging("pf-plant", common.log_level);
    pf::plant::PlantConfig config = pf::plant::load_plant_config(common.config_path);
    if (!clock.empty()) config.clock = pf::service::parse_clock_mode(clock);
    if (!profile.empty()) config.profile = profile;
    if (!noise.empty()) config.noise = noise;
    if (seed) config.seed = *seed;
    if (duration) config.duration_s = *duration;
    if (!fault.empty()) config.fault = fault;
    if (!lookahead.empty()) config.lookahead = lookahead == "on";
    auto split = [](const std::string& s) {
      std::vector<std::string> out;
      std::stringstream in(s);
      for (std::string item; std::getline(in, item, ',');)
        if (!item.empty()) out.push_back(item);
      return out;
    };
    if (!wait_for.empty()) {
      (config.clock == pf::service::ClockMode::Realtime ? config.realtime_wait_for : config.wait_for) =
          split(wait_for);
    }
    if (!end_ack_from.empty()) config.end_ack_from = split(end_ack_from);
    if (!sensors.empty()) {
      config.lockstep_sensors = split(sensors);
      if (const std::string why = pf::plant::sensor_names_problem(config.lockstep_sensors); !why.empty())
        throw std::runtime_error("--sensors: " + why);
    }
    const auto rates = pf::control::load_profile(config.profile);
    const double att = attitude_rate.value_or(config.attitude_rate_hz > 0 ? config.attitude_rate_hz
                                                                          : rates.attitude_rate_hz);
    const double pos = config.position_rate_hz > 0 ? config.position_rate_hz : rates.position_rate_hz;
    const auto timing = pf::sim::LoopTiming::from_rates(att, std::min(pos, att), config.plant_substeps);
    pf::plant::PlantNode node(config, common, timing);
    return pf::dds::run_loop("pf-plant", [&] { return node.run(); });
  });
}
