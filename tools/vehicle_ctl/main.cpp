// pf-vehicle-ctl: the operator's ARM / DISARM / KILL and a look at the vehicle's state.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>

#include "dds/app.hpp"
#include "vehicle_ctl/commands.hpp"

namespace {

constexpr int kExitUsage = 2;

constexpr const char* kFooter = R"(TOPICS
  writes pf/vehicle/control   VehicleControl (ARM, DISARM, KILL); the vehicle and the controller read it
  reads  pf/vehicle/status    VehicleStatus, from the vehicle (pf-plant or a drone bridge)
  reads  pf/controller/status ControllerStatus, from pf-controller

Options may follow the subcommand, e.g. `pf-vehicle-ctl arm --wait-ready 30 --domain 3`.

EXIT STATUS
  0  arm/disarm/kill: the vehicle's status confirmed it; status: a vehicle status was printed
  1  refused (the vehicle's reason is printed), not confirmed within --timeout, or no vehicle heard
  2  the command line was refused
)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pf-vehicle-ctl: arm, disarm or kill a vehicle and show its status (the vehicle decides; this tool "
      "asks\n"
      "and reports the vehicle's answer)"};
  app.footer(kFooter);
  app.require_subcommand(1);
  // Subcommands hand options they do not know to the top level, so the launcher's trailing
  // --domain N --vehicle ID work after the subcommand.
  app.fallthrough();

  pf::dds::CommonOptions common;
  common.log_level = "warn";  // stdout carries the answer; DDS chatter stays out of it
  pf::dds::add_common_options(app, common);
  app.remove_option(app.get_option("--config"));  // a tool with nothing to configure

  pf::vehicle_ctl::Options options;
  const char* user = std::getenv("USER");
  options.sender = pf::vehicle_ctl::default_sender(user, static_cast<long>(::getpid()));
  app.add_option("--sender", options.sender,
                 "Who asks, as the vehicle logs and reports it (at most 64 characters; default\n"
                 "pf-vehicle-ctl@$USER, or pf-vehicle-ctl@pid-PID without USER)")
      ->type_name("NAME");
  app.add_option("--timeout", options.timeout_s,
                 "Seconds to wait for the vehicle's answer (and to hear it at all)")
      ->type_name("S")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--json", options.json, "One JSON object per line instead of text");

  auto* arm = app.add_subcommand(
      "arm",
      "Send ARM, wait for the vehicle status to say armed. The vehicle refuses unless the controller's last\n"
      "command is fresh and says its inputs (pose, IMU, set-point) are fresh, and while killed; a refusal\n"
      "prints the vehicle's reason. --wait-ready S first waits up to S s for the status to say armable,\n"
      "printing once a second what is missing, then sends ARM. The controller takes ARM too: when its\n"
      "status is heard, arm also waits for it to say FLYING.");
  arm->add_option_function<double>(
         "--wait-ready", [&](const double& s) { options.wait_ready_s = s; },
         "Seconds to wait for the vehicle to become armable before sending ARM")
      ->check(CLI::NonNegativeNumber);
  app.add_subcommand(
      "disarm", "Send DISARM (motors off; also clears a KILL), wait for the vehicle status to say disarmed");
  app.add_subcommand(
      "kill",
      "Send KILL (motors off at once, latched until DISARM then ARM), wait for the vehicle status\n"
      "to say killed. KILL is sent even when no vehicle status is heard, and repeated until confirmed.");
  auto* status = app.add_subcommand(
      "status",
      "Print the latest vehicle status (arming, motors, command freshness, armable, counters, reason, last\n"
      "sender) and controller status (mode, inputs fresh, reason). --watch: on every change and once a "
      "second\n"
      "until Ctrl-C.");
  status->add_flag("--watch", options.watch, "Keep printing until Ctrl-C");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::ParseError& error) {
    app.exit(error);
    return kExitUsage;
  }
  options.domain = common.domain;
  options.vehicle = common.vehicle;

  return pf::dds::guarded_main("pf-vehicle-ctl", [&] {
    pf::dds::setup_logging("pf-vehicle-ctl", common.log_level);
    if (status->parsed()) return pf::vehicle_ctl::run_status(options);
    const auto action = pf::vehicle_ctl::parse_action(app.get_subcommands().front()->get_name());
    return pf::vehicle_ctl::run_control(*action, options);
  });
}
