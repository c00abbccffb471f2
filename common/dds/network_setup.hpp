#pragma once
// Which network a participant lives on. The default is loopback (profiles.xml: 127.0.0.1 and
// shared memory, unicast discovery among the host's participants). "lab" is the multi-host setup:
// UDPv4 on one named address of this host, discovery through Fast DDS discovery servers (one, or a
// redundant second), shared memory kept for peers on the same host. Chosen per process through
// the environment, so a launch file sets it per host:
//   PF_DDS_NETWORK=lab  PF_DDS_ADDRESS=10.77.0.2  PF_DDS_DISCOVERY_SERVERS=10.77.0.2:11811[,10.77.0.3:11811]
// Server i of the list is the one started with id i (pf-discovery --id i): its GUID prefix is
// Fast DDS's default server prefix for that id, which is how clients know it.
// PF_DDS_PEERS=10.77.0.1,10.77.0.2,... (the lab hosts' addresses) is the other way to discover:
// unicast announcements to every participant port of each host, no server. It is the only one with
// DDS-Security on Fast DDS before 2.10, which has no secure discovery server (a secure client's
// EDP with a server fails, and with RTPS protection on it aborts): with PF_DDS_SECURITY set the
// peers are used and the servers left alone.
#include <cstdint>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>
#include <vector>

namespace pf::dds {

struct NetworkEndpoint {
  std::string address;  // dotted IPv4
  uint16_t port = 0;
};

struct NetworkSetup {
  enum class Kind { Loopback, Lab };
  enum class Discovery { Servers, Peers };
  Kind kind = Kind::Loopback;
  std::string address;                       // lab: this host's address on the lab network
  std::vector<NetworkEndpoint> servers;      // lab: discovery servers, in id order
  std::vector<std::string> peers;            // lab: every host's address
  Discovery discovery = Discovery::Servers;  // Peers with servers given: DDS-Security, no secure server
};

// True where Fast DDS can run a discovery server with DDS-Security (2.10 and later).
bool secure_discovery_server_supported();

// Parses the values (nullptr or "" = unset); throws DdsError naming the variable and what is wrong
// with it. Loopback unless network is "lab"; address, servers and peers are refused without it.
// `secure`: DDS-Security is on (PF_DDS_SECURITY), which decides between servers and peers.
NetworkSetup parse_network_setup(const char* network, const char* address, const char* servers,
                                 const char* peers = nullptr, bool secure = false);
NetworkSetup network_setup_from_env();

// Rewrites a participant QoS loaded from a passiflight profile for the lab network (no-op for
// loopback): its UDPv4 transports whitelist `address` only, its locators are on `address`, and
// discovery is as a client of every server, or by unicast to the peers (no multicast either way).
void apply_network_setup(const NetworkSetup& setup, eprosima::fastdds::dds::DomainParticipantQos& qos);

// The same, as discovery server `id` listening on servers[id] (which must be this host's address).
void apply_discovery_server_role(const NetworkSetup& setup, std::size_t id,
                                 eprosima::fastdds::dds::DomainParticipantQos& qos);

// "loopback", "lab 10.77.0.2, discovery servers 10.77.0.2:11811" or "lab 10.77.0.2, discovery
// through the peers 10.77.0.1 10.77.0.2 (why)".
std::string describe(const NetworkSetup& setup);

}  // namespace pf::dds
