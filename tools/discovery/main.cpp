// pf-discovery: a Fast DDS discovery server for the lab network (network_setup.hpp). Created
// through pf::dds::Participant like every passiflight participant, so it listens on the lab
// address alone, behind the RTPS screen. Clients list it in PF_DDS_DISCOVERY_SERVERS; a second
// one (--id 1) makes discovery survive the loss of the first. It is a BACKUP server: its state is
// kept in a file, so a restarted server takes up where the old one stopped (clients still hold its
// sequence numbers and would ignore a server that started from scratch under the same identity).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "dds/app.hpp"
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
    pf::dds::Participant participant(common.domain, "pf-discovery",
                                     pf::dds::participant_profile_for(pf::dds::QosSet::Realtime), id);
    spdlog::info("discovery server {} on {}:{} (domain {})", id, network.servers.at(id).address,
                 network.servers.at(id).port, common.domain);
    while (!pf::dds::StopSignal::wait_for(std::chrono::milliseconds(200))) {
    }
    spdlog::info("stopping");
    return 0;
  });
}
