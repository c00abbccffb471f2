#include "dds/network_setup.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/config.h>
#include <fastrtps/utils/IPLocator.h>

#include <cstdlib>
#include <sstream>

#include "dds/discovery_restart.hpp"
#include "dds/error.hpp"

namespace pf::dds {
namespace {

namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

bool is_ipv4(const std::string& text) {
  in_addr a{};
  return inet_pton(AF_INET, text.c_str(), &a) == 1;
}

std::string value(const char* v) { return v == nullptr ? std::string() : std::string(v); }

NetworkEndpoint parse_endpoint(const std::string& item) {
  const auto colon = item.rfind(':');
  const std::string where = "PF_DDS_DISCOVERY_SERVERS entry '" + item + "'";
  if (colon == std::string::npos) throw DdsError(where + ": expected ADDRESS:PORT");
  const std::string address = item.substr(0, colon), port_text = item.substr(colon + 1);
  if (!is_ipv4(address)) throw DdsError(where + ": '" + address + "' is not an IPv4 address");
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (port_text.empty() || *end != '\0' || port < 1 || port > 65535) {
    throw DdsError(where + ": port '" + port_text + "' is not 1..65535");
  }
  return {address, static_cast<uint16_t>(port)};
}

Locator_t udp_locator(const std::string& address, uint16_t port) {
  Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(l, address);
  l.port = port;
  return l;
}

// The profile's UDPv4 descriptors, copied with the whitelist narrowed to the lab address.
void narrow_transports(const std::string& address, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  for (auto& t : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      auto copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
      copy->interfaceWhiteList = {address};
      t = copy;
    }
  }
}

void lab_locators(const std::string& address, uint16_t metatraffic_port,
                  eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(udp_locator(address, metatraffic_port));
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.initialPeersList.clear();
  // Realtime profiles name their data locator (127.0.0.1); lockstep ones leave it to SHM + whitelist.
  auto& data = qos.wire_protocol().default_unicast_locator_list;
  if (!data.empty()) {
    data.clear();
    data.push_back(udp_locator(address, 0));
  }
  qos.wire_protocol().default_multicast_locator_list.clear();
}

}  // namespace

bool secure_discovery_server_supported() {
  return FASTRTPS_VERSION_MAJOR > 2 || (FASTRTPS_VERSION_MAJOR == 2 && FASTRTPS_VERSION_MINOR >= 10);
}

NetworkSetup parse_network_setup(const char* network, const char* address, const char* servers,
                                 const char* peers, bool secure) {
  NetworkSetup s;
  const std::string n = value(network), a = value(address), list = value(servers), peer_list = value(peers);
  if (n.empty() || n == "loopback") {
    if (!a.empty() || !list.empty() || !peer_list.empty()) {
      throw DdsError(
          "PF_DDS_ADDRESS / PF_DDS_DISCOVERY_SERVERS / PF_DDS_PEERS are set but PF_DDS_NETWORK is not 'lab'");
    }
    return s;
  }
  if (n != "lab") throw DdsError("PF_DDS_NETWORK='" + n + "': expected loopback or lab");
  s.kind = NetworkSetup::Kind::Lab;
  if (a.empty())
    throw DdsError("PF_DDS_NETWORK=lab needs PF_DDS_ADDRESS (this host's IPv4 address on the lab network)");
  if (!is_ipv4(a)) throw DdsError("PF_DDS_ADDRESS='" + a + "' is not an IPv4 address");
  s.address = a;
  std::stringstream items(list);
  for (std::string item; std::getline(items, item, ',');) s.servers.push_back(parse_endpoint(item));
  std::stringstream peer_items(peer_list);
  for (std::string item; std::getline(peer_items, item, ',');) {
    if (!is_ipv4(item)) throw DdsError("PF_DDS_PEERS entry '" + item + "' is not an IPv4 address");
    s.peers.push_back(item);
  }
  if (secure && !secure_discovery_server_supported()) {
    if (s.peers.empty()) {
      throw DdsError(
          "DDS-Security on the lab network needs PF_DDS_PEERS (every lab host's address): this Fast DDS (" +
          std::to_string(FASTRTPS_VERSION_MAJOR) + "." + std::to_string(FASTRTPS_VERSION_MINOR) +
          ") has no secure discovery server; 2.10 brought it");
    }
    s.discovery = NetworkSetup::Discovery::Peers;
    return s;
  }
  if (!s.servers.empty()) return s;
  if (s.peers.empty()) {
    throw DdsError(
        "PF_DDS_NETWORK=lab needs PF_DDS_DISCOVERY_SERVERS (ADDRESS:PORT[,ADDRESS:PORT]) or PF_DDS_PEERS "
        "(ADDRESS[,ADDRESS...])");
  }
  s.discovery = NetworkSetup::Discovery::Peers;
  return s;
}

NetworkSetup network_setup_from_env() {
  const char* security = std::getenv("PF_DDS_SECURITY");
  return parse_network_setup(std::getenv("PF_DDS_NETWORK"), std::getenv("PF_DDS_ADDRESS"),
                             std::getenv("PF_DDS_DISCOVERY_SERVERS"), std::getenv("PF_DDS_PEERS"),
                             security != nullptr && *security != '\0');
}

void apply_network_setup(const NetworkSetup& setup, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (setup.kind == NetworkSetup::Kind::Loopback) return;
  narrow_transports(setup.address, qos);
  lab_locators(setup.address, 0, qos);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  if (setup.discovery == NetworkSetup::Discovery::Peers) {
    // SIMPLE discovery announced by unicast to every participant port (maxInitialPeersRange) of
    // each host; with the unicast locators set, Fast DDS adds no multicast one.
    discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::SIMPLE;
    discovery.m_DiscoveryServers.clear();
    for (const auto& peer : setup.peers) {
      qos.wire_protocol().builtin.initialPeersList.push_back(udp_locator(peer, 0));
    }
    return;
  }
  discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers.clear();
  for (std::size_t id = 0; id < setup.servers.size(); ++id) {
    rtps::RemoteServerAttributes server;
    rtps::get_server_client_default_guidPrefix(static_cast<int>(id), server.guidPrefix);
    server.metatrafficUnicastLocatorList.push_back(
        udp_locator(setup.servers[id].address, setup.servers[id].port));
    discovery.m_DiscoveryServers.push_back(server);
  }
}

void apply_discovery_server_role(const NetworkSetup& setup, std::size_t id,
                                 eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (setup.kind != NetworkSetup::Kind::Lab) throw DdsError("a discovery server needs PF_DDS_NETWORK=lab");
  if (setup.discovery != NetworkSetup::Discovery::Servers) {
    throw DdsError("a discovery server on a lab network that discovers through its peers (" +
                   describe(setup) + ")");
  }
  if (id >= setup.servers.size()) {
    throw DdsError("discovery server id " + std::to_string(id) +
                   " has no entry in PF_DDS_DISCOVERY_SERVERS (" + std::to_string(setup.servers.size()) +
                   " listed)");
  }
  const auto& self = setup.servers[id];
  if (self.address != setup.address) {
    throw DdsError("discovery server " + std::to_string(id) + " is listed at " + self.address +
                   " but PF_DDS_ADDRESS is " + setup.address);
  }
  narrow_transports(setup.address, qos);
  lab_locators(setup.address, self.port, qos);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  // BACKUP: a server that keeps its discovery state in a file (server-<prefix>.db in its working
  // directory) and takes it up again after a restart. That alone does not make its clients listen
  // to a restarted server (discovery_restart.hpp); the lease below and pf-discovery's wait do.
  discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::BACKUP;
  discovery.m_DiscoveryServers.clear();
  // Clients time a server out by the lease it announces: a short one lets a restarted server be
  // greeted as new soon (discovery_restart.hpp).
  const auto seconds = [](std::chrono::milliseconds ms) {
    return eprosima::fastrtps::Duration_t(static_cast<double>(ms.count()) / 1000.0);
  };
  discovery.leaseDuration = seconds(kDiscoveryServerLease);
  discovery.leaseDuration_announcementperiod = seconds(kDiscoveryServerAnnouncement);
  rtps::GuidPrefix_t prefix;
  rtps::get_server_client_default_guidPrefix(static_cast<int>(id), prefix);
  qos.wire_protocol().prefix = prefix;
}

std::string describe(const NetworkSetup& setup) {
  if (setup.kind == NetworkSetup::Kind::Loopback) return "loopback";
  std::string out = "lab " + setup.address;
  if (setup.discovery == NetworkSetup::Discovery::Peers) {
    out += ", discovery through the peers";
    for (const auto& p : setup.peers) out += " " + p;
    // Servers given and peers used: only DDS-Security on a Fast DDS without a secure server does that.
    if (!setup.servers.empty()) out += " (DDS-Security: this Fast DDS has no secure discovery server)";
    return out;
  }
  out += ", discovery servers";
  for (const auto& s : setup.servers) out += " " + s.address + ":" + std::to_string(s.port);
  return out;
}

}  // namespace pf::dds
