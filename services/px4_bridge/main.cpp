// pf-px4-bridge: a PX4 autopilot as passiflight's vehicle, over PX4's own DDS interface (the
// Micro XRCE-DDS Agent), in thrust-and-torque offboard mode.
#include <CLI/CLI.hpp>

#include "dds/app.hpp"
#include "px4_bridge/px4_bridge_node.hpp"

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  CLI::App app{
      "pf-px4-bridge: flies a PX4 vehicle (firmware v1.15 layouts) with passiflight's commands.\n"
      "  reads:  pf/vehicle/command, pf/vehicle/control (ARM/DISARM/KILL), pf/mocap/pose,\n"
      "          rt/[NS/]fmu/out/{vehicle_status, vehicle_command_ack, vehicle_odometry}\n"
      "  writes: pf/vehicle/imu, pf/vehicle/status, pf/health,\n"
      "          rt/[NS/]fmu/in/{offboard_control_mode, vehicle_thrust_setpoint, vehicle_torque_setpoint,\n"
      "          vehicle_command, vehicle_visual_odometry}\n"
      "Commands pass the vehicle base's checks (finite, armed, fresh), are converted from N and N m to\n"
      "PX4's normalised values with the airframe in --config, and reach PX4 only while PX4 reports\n"
      "armed in OFFBOARD. ARM asks PX4 for OFFBOARD, then ARM; stale commands stop the setpoints and\n"
      "ask PX4 for the configured failsafe (offboard.failsafe); OFFBOARD is never re-entered without\n"
      "a new ARM. --config is required (services/px4_bridge/px4_bridge.yaml documents every key).",
      "pf-px4-bridge"};
  pf::dds::add_common_options(app, common);
  std::string release, ns;
  app.add_option("--release", release, "PX4 firmware line (overrides the config; default v1.15)");
  app.add_option("--namespace", ns, "PX4's DDS namespace, e.g. uav_1 (overrides the config)");
  CLI11_PARSE(app, argc, argv);
  return pf::dds::guarded_main("pf-px4-bridge", [&] {
    pf::dds::setup_logging("pf-px4-bridge", common.log_level);
    auto config = pf::px4_bridge::load_bridge_config(common.config_path);
    if (!release.empty()) config.release = release;
    if (!ns.empty()) config.ns = ns;
    pf::px4_bridge::Px4BridgeNode node(config, common);
    return pf::dds::run_loop("pf-px4-bridge", [&] { return node.run(); });
  });
}
