// pf-setpoint: publishes position/velocity/yaw set-points from a mission file.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "config/yaml_config.hpp"
#include "dds/app.hpp"
#include "setpoint/setpoint_node.hpp"
#include "support/clock_qos.hpp"
#include "support/close_guard.hpp"

namespace {

struct FileConfig {
  std::string source = "mission";
  std::string mission = "square";
  pf::setpoint::SetpointNodeConfig node;
};

FileConfig load(const std::string& path) {
  FileConfig c;
  if (path.empty()) return c;
  const auto root = pf::config::Node::load_file(path);
  root.require_keys_within(
      {"source", "mission", "clock", "republish_period_s", "rate_hz", "priority", "lockstep_node"});
  root.read_choice("source", c.source, {"mission"});
  root.read("mission", c.mission);
  std::string clock = pf::service::to_string(c.node.clock);
  root.read_choice("clock", clock, {"lockstep", "realtime"});
  c.node.clock = pf::service::parse_clock_mode(clock);
  root.read("republish_period_s", c.node.republish_period_s, {0.0, 3600.0});
  root.read("rate_hz", c.node.rate_hz, {0.1, 1000.0});
  root.read("priority", c.node.priority, {1, 255});
  root.read("lockstep_node", c.node.lockstep_node);
  if (const std::string why = pf::service::lockstep_node_problem(c.node.lockstep_node); !why.empty())
    root.fail_key("lockstep_node", why);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  CLI::App app{
      "pf-setpoint: set-point publisher. Source: a mission file of time-stamped waypoints (the\n"
      "paper's square ships as 'square'); a waypoint holds from its time until the next one's.\n"
      "  reads:  pf/lockstep/clock (lockstep: mission time = simulated time)\n"
      "  writes: pf/setpoint (Setpoint, source 'mission', priority 100: a joystick at 200 takes\n"
      "          over), pf/lockstep/ack (lockstep), pf/health\n"
      "A malformed mission (NaN, unknown key, out-of-range value) is refused at start with the\n"
      "file, the key and the reason.",
      "pf-setpoint"};
  pf::dds::add_common_options(app, common);
  std::string clock, mission, fault, lockstep_node;
  app.add_option("--clock", clock, "lockstep | realtime (overrides the config)");
  app.add_option("--mission", mission, "Mission: square or a YAML file");
  app.add_option("--lockstep-node", lockstep_node,
                 "Lockstep: this source's ack name (default setpoint) and health name pf-<name>");
  app.add_option("--fault", fault, "Lockstep fault injection: stop@SECONDS (no set-point from then on)");
  CLI11_PARSE(app, argc, argv);

  return pf::dds::guarded_main("pf-setpoint", [&] {
    pf::dds::setup_logging("pf-setpoint", common.log_level);
    FileConfig config = load(common.config_path);
    if (!clock.empty()) config.node.clock = pf::service::parse_clock_mode(clock);
    if (!mission.empty()) config.mission = mission;
    config.node.fault = fault;
    if (!lockstep_node.empty()) {
      if (const std::string why = pf::service::lockstep_node_problem(lockstep_node); !why.empty())
        throw std::runtime_error("--lockstep-node: " + why);
      config.node.lockstep_node = lockstep_node;
    }
    // Parse the mission before touching DDS: a bad file is refused before anything flies.
    pf::setpoint::MissionSource source(pf::mission::load_mission(config.mission));
    pf::dds::Participant participant(common.domain, "pf-setpoint",
                                     pf::service::participant_profile(config.node.clock));
    pf::dds::HealthPublisher health(participant, common.vehicle, "pf-" + config.node.lockstep_node);
    pf::setpoint::SetpointNode node(participant, common.vehicle, source, config.node);
    pf::service::CloseParticipantFirst close_first(participant);
    spdlog::info("mission {}, clock {}", config.mission, pf::service::to_string(config.node.clock));
    health.set(pf::msg::HEALTH_READY, "mission " + config.mission);
    const int rc = pf::dds::run_loop("pf-setpoint", [&] { return node.run(); });
    health.set(pf::msg::HEALTH_STOPPING, "stopped");
    return rc;
  });
}
