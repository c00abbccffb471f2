// pf-topic: inspect a running passiflight system (list / echo / hz), like `ros2 topic`.
#include <CLI/CLI.hpp>

#include "dds/app.hpp"
#include "topic/topic_commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pf-topic: list, echo and measure passiflight DDS topics (readers only)"};
  app.require_subcommand(1);
  std::uint32_t domain = 0;
  std::string log_level = "warn";
  app.add_option("--domain", domain, "DDS domain (0..232)")->check(CLI::Range(0, 232));
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error");

  pf::topic::ListOptions list;
  auto* list_cmd = app.add_subcommand("list", "Topics on the domain with type and writer/reader counts");
  list_cmd->add_option("--wait", list.wait_s, "Discovery time before printing [s] (default 2)")
      ->check(CLI::NonNegativeNumber);
  list_cmd->add_option("--domain", domain, "DDS domain (0..232)")->check(CLI::Range(0, 232));

  pf::topic::EchoOptions echo;
  bool once = false;
  auto* echo_cmd = app.add_subcommand("echo", "Print every sample of TOPIC (field: value blocks, or CSV)");
  echo_cmd->add_option("topic", echo.topic, "Topic name, e.g. pf/setpoint")->required();
  echo_cmd->add_flag("--once", once, "Print one sample and exit");
  echo_cmd->add_option_function<std::uint64_t>(
      "--count", [&](const std::uint64_t& n) { echo.count = n; }, "Exit after N samples");
  echo_cmd->add_flag("--csv", echo.csv, "CSV rows with a header line (the logger's columns)");
  echo_cmd->add_option("--domain", domain, "DDS domain (0..232)")->check(CLI::Range(0, 232));

  pf::topic::HzOptions hz;
  auto* hz_cmd = app.add_subcommand("hz", "Print the receive rate of TOPIC every second");
  hz_cmd->add_option("topic", hz.topic, "Topic name, e.g. pf/vehicle/imu")->required();
  hz_cmd->add_option("--window", hz.window, "Intervals in the statistics (default 10000)")
      ->check(CLI::PositiveNumber);
  hz_cmd->add_option_function<std::uint64_t>(
      "--count", [&](const std::uint64_t& n) { hz.count = n; }, "Exit after N reports");
  hz_cmd->add_option("--domain", domain, "DDS domain (0..232)")->check(CLI::Range(0, 232));

  // Options may follow the subcommand: `pf-topic echo pf/setpoint --security DIR`.
  for (CLI::App* a : {&app, list_cmd, echo_cmd, hz_cmd}) pf::dds::add_security_options(*a);
  CLI11_PARSE(app, argc, argv);
  return pf::dds::guarded_main("pf-topic", [&] {
    pf::dds::setup_logging("pf-topic", log_level);
    if (list_cmd->parsed()) {
      list.domain = domain;
      return pf::topic::run_list(list);
    }
    if (echo_cmd->parsed()) {
      echo.domain = domain;
      if (once) echo.count = 1;
      return pf::topic::run_echo(echo);
    }
    hz.domain = domain;
    return pf::topic::run_hz(hz);
  });
}
