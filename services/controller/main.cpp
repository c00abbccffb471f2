// pf-controller: the quaternion passivity-based controller as a service.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "config/yaml_config.hpp"
#include "controller/controller_node.hpp"
#include "dds/app.hpp"
#include "support/close_guard.hpp"

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  CLI::App app{
      "pf-controller: PBC of Guerrero-Sanchez et al. (2017). Position loop on each mocap sample\n"
      "(F_u, q_d of eq. 23, f_th), attitude loop on each IMU sample (torque of eq. 34 with 20).\n"
      "  reads:  pf/mocap/pose, pf/vehicle/imu, pf/setpoint, pf/lockstep/clock (lockstep)\n"
      "  writes: pf/vehicle/command (ActuatorCommand), pf/controller/status, pf/health\n"
      "Set-points with NaN/inf are dropped, counted and logged; the last valid one stays in force.",
      "pf-controller"};
  pf::dds::add_common_options(app, common);
  std::string clock = "lockstep", profile = "lab";
  app.add_option("--clock", clock, "lockstep | realtime")->check(CLI::IsMember({"lockstep", "realtime"}))->capture_default_str();
  app.add_option("--profile", profile, "Controller profile: paper, lab or a YAML file (also accepted as 'profile:' in --config)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  return pf::dds::guarded_main("pf-controller", [&] {
    pf::dds::setup_logging("pf-controller", common.log_level);
    std::string profile_name = profile;
    if (!common.config_path.empty()) {
      const auto root = pf::config::Node::load_file(common.config_path);
      root.require_keys_within({"profile", "clock"});
      if (!app.count("--profile")) root.read("profile", profile_name);
      if (!app.count("--clock")) root.read_choice("clock", clock, {"lockstep", "realtime"});
    }
    const auto loaded = pf::control::load_profile(profile_name);
    pf::dds::Participant participant(common.domain, "pf-controller");
    pf::dds::HealthPublisher health(participant, common.vehicle, "pf-controller");
    pf::controller::ControllerNode node(participant, common.vehicle, loaded, pf::service::parse_clock_mode(clock));
    pf::service::CloseParticipantFirst close_first(participant);
    spdlog::info("profile {} (K_pr {}, K_vr {}), clock {}", loaded.name, loaded.pbc.gains.k_pr.x(), loaded.pbc.gains.k_vr.x(), clock);
    health.set(pf::msg::HEALTH_READY, "profile " + loaded.name);
    const int rc = node.run();
    health.set(pf::msg::HEALTH_STOPPING, "stopped");
    return rc;
  });
}
