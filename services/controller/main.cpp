// pf-controller: the quaternion passivity-based controller as a service.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "config/yaml_config.hpp"
#include "controller/controller_node.hpp"
#include "dds/app.hpp"
#include "support/clock_qos.hpp"
#include "support/close_guard.hpp"

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  CLI::App app{
      "pf-controller: PBC of Guerrero-Sanchez et al. (2017). Position loop on each mocap sample\n"
      "(F_u, q_d of eq. 23, f_th), attitude loop on each IMU sample (torque of eq. 34 with 20).\n"
      "  reads:  pf/mocap/pose, pf/vehicle/imu, pf/setpoint, pf/vehicle/control, pf/lockstep/clock "
      "(lockstep)\n"
      "  writes: pf/vehicle/command (ActuatorCommand), pf/controller/status, pf/lockstep/ack, pf/health\n"
      "Set-points with NaN/inf are dropped, counted and logged; the last valid one stays in force.\n"
      "Watchdog (config 'failsafe:'): pose lost (stopped, frozen or untracked) -> FAILSAFE: level, yaw\n"
      "held, a descent at failsafe.descent_speed_mps on a dead-reckoned height, then motors off; IMU lost\n"
      "-> no commands (the vehicle's own timeout cuts); set-point lost -> the last one holds. Leaving\n"
      "FAILSAFE needs a new ARM. In lockstep the ages are simulated time and it arms itself at start.",
      "pf-controller"};
  pf::dds::add_common_options(app, common);
  std::string clock = "lockstep", profile = "lab", fault;
  app.add_option("--clock", clock, "lockstep | realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--profile", profile,
                 "Controller profile: paper, lab or a YAML file (also accepted as 'profile:' in --config)")
      ->capture_default_str();
  app.add_option("--fault", fault, "Lockstep fault injection: stop@SECONDS (no command from then on)");
  CLI11_PARSE(app, argc, argv);

  return pf::dds::guarded_main("pf-controller", [&] {
    pf::dds::setup_logging("pf-controller", common.log_level);
    std::string profile_name = profile;
    pf::controller::ControllerNodeConfig node_config;
    if (!common.config_path.empty()) {
      const auto root = pf::config::Node::load_file(common.config_path);
      root.require_keys_within({"profile", "clock", "failsafe", "arm_at_start", "handover"});
      if (!app.count("--profile")) root.read("profile", profile_name);
      if (!app.count("--clock")) root.read_choice("clock", clock, {"lockstep", "realtime"});
      if (root.has("failsafe"))
        node_config.failsafe = pf::controller::read_failsafe_config(root.child("failsafe"));
      root.read("arm_at_start", node_config.arm_at_start);
      if (root.has("handover")) {
        const auto h = root.child("handover");
        h.require_keys_within({"speed_mps", "yaw_rate_rad_s"});
        h.read("speed_mps", node_config.handover.speed_mps, {0.0, 10.0, true});
        h.read("yaw_rate_rad_s", node_config.handover.yaw_rate_rad_s, {0.0, 10.0, true});
      }
    }
    node_config.clock = pf::service::parse_clock_mode(clock);
    node_config.fault = fault;
    const auto loaded = pf::control::load_profile(profile_name);
    pf::dds::Participant participant(common.domain, "pf-controller",
                                     pf::service::participant_profile(node_config.clock));
    pf::dds::HealthPublisher health(participant, common.vehicle, "pf-controller");
    pf::controller::ControllerNode node(participant, common.vehicle, loaded, node_config, health);
    pf::service::CloseParticipantFirst close_first(participant);
    spdlog::info("profile {} (K_pr {}, K_vr {}), clock {}", loaded.name, loaded.pbc.gains.k_pr.x(),
                 loaded.pbc.gains.k_vr.x(), clock);
    health.set(pf::msg::HEALTH_READY, "profile " + loaded.name + "; mode IDLE: not armed");
    const int rc = pf::dds::run_loop("pf-controller", [&] { return node.run(); });
    health.set(pf::msg::HEALTH_STOPPING, "stopped");
    return rc;
  });
}
