// pf-joystick: fly the vehicle with a gamepad (Linux joystick API), as in the paper's experiments.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "dds/app.hpp"
#include "joystick/joystick_config.hpp"
#include "joystick/joystick_node.hpp"
#include "joystick/js_device.hpp"
#include "support/close_guard.hpp"

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  CLI::App app{
      "pf-joystick: gamepad set-point source (realtime only). The sticks command horizontal velocity\n"
      "(in the set-point's heading frame), climb rate and yaw rate, integrated into a position + yaw\n"
      "set-point with velocity feed-forward, acceleration-limited and kept inside a workspace box.\n"
      "Buttons act on their rising edge: arm, disarm, kill (works in every state), take-off, land, and\n"
      "source (give command back to the mission / take it). A stick moved while the mission commands\n"
      "takes command at once. Device lost -> the set-point brakes and holds; back -> sticks ignored\n"
      "until centred. Mappings ship for dualshock3, dualshock4, xbox (common/joystick/mappings).\n"
      "  reads:  the device (a /dev/input/jsN path, auto, or a FIFO carrying js_event records),\n"
      "          pf/mocap/pose and pf/controller/status (where to take command from)\n"
      "  writes: pf/joystick/raw (on every change), pf/setpoint (source 'joystick', priority 200),\n"
      "          pf/vehicle/control (ARM, DISARM, KILL), pf/health",
      "pf-joystick"};
  pf::dds::add_common_options(app, common);
  std::string device, mapping;
  app.add_option("--device", device,
                 "Device path, a FIFO of js_event records, or auto (overrides the config)");
  app.add_option("--mapping", mapping, "Gamepad mapping: dualshock3, dualshock4, xbox or a YAML file");
  CLI11_PARSE(app, argc, argv);

  return pf::dds::guarded_main("pf-joystick", [&] {
    pf::dds::setup_logging("pf-joystick", common.log_level);
    auto config = pf::joystick::load_joystick_config(common.config_path);
    if (!device.empty()) config.device = device;
    if (!mapping.empty()) config.mapping = mapping;
    // Files before DDS: a bad mapping or config is refused before anything flies.
    pf::joystick::JoystickPilot pilot(pf::joystick::load_mapping(config.mapping), config.pilot);
    pf::joystick::JsDevice js(config.device);
    pf::dds::Participant participant(common.domain, "pf-joystick",
                                     pf::dds::participant_profile_for(pf::dds::QosSet::Realtime));
    pf::dds::HealthPublisher health(participant, common.vehicle, "pf-joystick");
    pf::joystick::JoystickNode node(participant, common.vehicle, js, pilot, config, health);
    pf::service::CloseParticipantFirst close_first(participant);
    spdlog::info("device {}, mapping {}, {} Hz, command at start: {}", config.device, pilot.mapping().name,
                 config.rate_hz, to_string(config.pilot.start_with));
    health.set(pf::msg::HEALTH_STARTING, "waiting for the gamepad " + config.device);
    const int rc = pf::dds::run_loop("pf-joystick", [&] { return node.run(); });
    health.set(pf::msg::HEALTH_STOPPING, "stopped");
    return rc;
  });
}
