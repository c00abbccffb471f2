// pf-discovery: a Fast DDS discovery server for the lab network (network_setup.hpp). Created
// through pf::dds::Participant like every passiflight participant, so it listens on the lab
// address alone, behind the RTPS screen. Clients list it in PF_DDS_DISCOVERY_SERVERS; a second
// one (--id 1) makes discovery survive the loss of the first. It is a BACKUP server (its state is
// kept in a file), and a server restarted soon after the last one waits out that one's lease
// first, so its clients greet it as new (discovery_restart.hpp).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "dds/app.hpp"
#include "dds/discovery_restart.hpp"
#include "dds/network_setup.hpp"

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  std::size_t id = 0;
  CLI::App app{
      "pf-discovery: Fast DDS discovery server number --id of the lab network. Needs PF_DDS_NETWORK=lab, "
      "PF_DDS_ADDRESS (this host's lab address) and PF_DDS_DISCOVERY_SERVERS, whose entry --id is this "
      "server's ADDRESS:PORT. Runs until SIGINT/SIGTERM."};
  pf::dds::add_common_options(app, common);
  app.add_option("--id", id, "Index of this server in PF_DDS_DISCOVERY_SERVERS (0 or 1)")
      ->capture_default_str();
  std::string state_dir;
  app.add_option("--state-dir", state_dir,
                 "Where the server keeps its discovery state across restarts (server-<prefix>.db; default: "
                 "$PF_RUN_DIR, else the current directory)");
  bool no_lease_wait = false;
  app.add_flag("--no-lease-wait", no_lease_wait,
               "Serve at once even when a predecessor was alive moments ago (for tools/bench-discovery: its "
               "clients then ignore this server until they time the old one out)");
  CLI11_PARSE(app, argc, argv);
  return pf::dds::guarded_main("pf-discovery", [&] {
    pf::dds::setup_logging("pf-discovery", common.log_level);
    const auto network = pf::dds::network_setup_from_env();
    if (state_dir.empty() && std::getenv("PF_RUN_DIR") != nullptr) state_dir = std::getenv("PF_RUN_DIR");
    // Fast DDS writes a BACKUP server's state into the working directory.
    if (!state_dir.empty() && ::chdir(state_dir.c_str()) != 0) {
      throw std::runtime_error("--state-dir " + state_dir + ": " + std::strerror(errno));
    }
    if (network.kind == pf::dds::NetworkSetup::Kind::Loopback) {
      // So one launch file serves both networks: on loopback its server has nothing to do.
      spdlog::warn(
          "not on the lab network (PF_DDS_NETWORK): loopback participants find each other without a "
          "server; idle until stopped");
      while (!pf::dds::StopSignal::wait_for(std::chrono::milliseconds(200))) {
      }
      return 0;
    }
    if (network.discovery == pf::dds::NetworkSetup::Discovery::Peers) {
      // The same launch file with DDS-Security on (Fast DDS 2.9): the participants find each other
      // through PF_DDS_PEERS, and a server would be one nobody talks to.
      spdlog::warn("{}: no server is needed; idle until stopped", pf::dds::describe(network));
      while (!pf::dds::StopSignal::wait_for(std::chrono::milliseconds(200))) {
      }
      return 0;
    }
    if (id >= network.servers.size()) {
      throw std::runtime_error("--id " + std::to_string(id) + ": PF_DDS_DISCOVERY_SERVERS lists " +
                               std::to_string(network.servers.size()) + " server(s)");
    }
    const pf::dds::DiscoveryAliveMarker marker(std::filesystem::current_path(), id);
    const auto previous_age = marker.age();
    const auto wait =
        no_lease_wait ? std::chrono::milliseconds{0} : pf::dds::discovery_restart_wait(previous_age);
    if (wait.count() > 0) {
      spdlog::info(
          "server {} was last alive {:.1f} s ago ({}): waiting {:.1f} s until its clients have let it go "
          "(lease {:.1f} s), so that they take this one as new",
          id, previous_age->count() / 1000.0, marker.path().string(), wait.count() / 1000.0,
          pf::dds::kDiscoveryServerLease.count() / 1000.0);
      if (pf::dds::StopSignal::wait_for(wait)) return 0;
    }
    pf::dds::Participant participant(common.domain, "pf-discovery",
                                     pf::dds::participant_profile_for(pf::dds::QosSet::Realtime), id);
    // A marker that cannot be kept costs only the wait of a later restart: never the server.
    bool marker_failed = false;
    const auto keep_marker = [&] {
      try {
        marker.touch();
        marker_failed = false;
      } catch (const std::exception& e) {
        if (!marker_failed) spdlog::warn("{} (a restart soon after will not wait for the lease)", e.what());
        marker_failed = true;
      }
    };
    keep_marker();
    spdlog::info("discovery server {} on {}:{} (domain {})", id, network.servers.at(id).address,
                 network.servers.at(id).port, common.domain);
    while (!pf::dds::StopSignal::wait_for(pf::dds::kDiscoveryAlivePeriod)) keep_marker();
    spdlog::info("stopping");
    return 0;
  });
}
