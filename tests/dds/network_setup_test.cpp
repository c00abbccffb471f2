// PF_DDS_NETWORK / PF_DDS_ADDRESS / PF_DDS_DISCOVERY_SERVERS / PF_DDS_PEERS: what each combination
// selects, what is refused with which words, and what it does to a participant's QoS.
#include "dds/network_setup.hpp"

#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "dds/error.hpp"

namespace pf::dds {
namespace {

namespace rtps = eprosima::fastrtps::rtps;

std::string refusal(const char* network, const char* address, const char* servers, const char* peers,
                    bool secure = false) {
  try {
    parse_network_setup(network, address, servers, peers, secure);
  } catch (const DdsError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(NetworkSetup, LoopbackIsTheDefaultAndRefusesLabSettings) {
  EXPECT_EQ(parse_network_setup(nullptr, nullptr, nullptr).kind, NetworkSetup::Kind::Loopback);
  EXPECT_EQ(parse_network_setup("loopback", "", "", "").kind, NetworkSetup::Kind::Loopback);
  EXPECT_NE(refusal(nullptr, nullptr, nullptr, "10.0.0.1").find("PF_DDS_NETWORK is not 'lab'"),
            std::string::npos);
  EXPECT_NE(refusal("wifi", nullptr, nullptr, nullptr).find("PF_DDS_NETWORK='wifi'"), std::string::npos);
}

TEST(NetworkSetup, LabDiscoversThroughItsServersWhenGivenBoth) {
  const auto s = parse_network_setup("lab", "10.0.0.2", "10.0.0.2:11811,10.0.0.3:11811", "10.0.0.2,10.0.0.3");
  EXPECT_EQ(s.discovery, NetworkSetup::Discovery::Servers);
  ASSERT_EQ(s.servers.size(), 2u);
  EXPECT_EQ(s.servers[1].port, 11811);
  EXPECT_EQ(describe(s), "lab 10.0.0.2, discovery servers 10.0.0.2:11811 10.0.0.3:11811");
}

TEST(NetworkSetup, LabWithPeersAloneDiscoversThroughThem) {
  const auto s = parse_network_setup("lab", "10.0.0.2", nullptr, "10.0.0.1,10.0.0.2");
  EXPECT_EQ(s.discovery, NetworkSetup::Discovery::Peers);
  EXPECT_EQ(describe(s), "lab 10.0.0.2, discovery through the peers 10.0.0.1 10.0.0.2");
}

TEST(NetworkSetup, LabNeedsAnAddressAndAWayToDiscover) {
  EXPECT_NE(refusal("lab", nullptr, "10.0.0.2:11811", nullptr).find("needs PF_DDS_ADDRESS"),
            std::string::npos);
  EXPECT_NE(refusal("lab", "10.0.0.2", nullptr, nullptr)
                .find("needs PF_DDS_DISCOVERY_SERVERS (ADDRESS:PORT[,ADDRESS:PORT]) or PF_DDS_PEERS"),
            std::string::npos);
  EXPECT_EQ(refusal("lab", "10.0.0.2", nullptr, "10.0.0.1,wifi"),
            "PF_DDS_PEERS entry 'wifi' is not an IPv4 address");
  EXPECT_EQ(refusal("lab", "10.0.0.2", "10.0.0.2:0", nullptr),
            "PF_DDS_DISCOVERY_SERVERS entry '10.0.0.2:0': port '0' is not 1..65535");
}

TEST(NetworkSetup, SecurityWithoutASecureDiscoveryServerUsesThePeers) {
  if (secure_discovery_server_supported()) GTEST_SKIP() << "this Fast DDS has a secure discovery server";
  const auto s = parse_network_setup("lab", "10.0.0.2", "10.0.0.2:11811", "10.0.0.1,10.0.0.2", true);
  EXPECT_EQ(s.discovery, NetworkSetup::Discovery::Peers);
  EXPECT_EQ(describe(s),
            "lab 10.0.0.2, discovery through the peers 10.0.0.1 10.0.0.2 (DDS-Security: this Fast DDS has no "
            "secure discovery server)");
  EXPECT_NE(refusal("lab", "10.0.0.2", "10.0.0.2:11811", nullptr, true)
                .find("DDS-Security on the lab network needs PF_DDS_PEERS"),
            std::string::npos);
}

TEST(NetworkSetup, PeersBecomeUnicastInitialPeersOnTheLabAddressAlone) {
  eprosima::fastdds::dds::DomainParticipantQos qos;
  qos.wire_protocol().builtin.initialPeersList.clear();
  apply_network_setup(parse_network_setup("lab", "10.0.0.2", nullptr, "10.0.0.1,10.0.0.2"), qos);
  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_EQ(builtin.discovery_config.discoveryProtocol, rtps::DiscoveryProtocol_t::SIMPLE);
  EXPECT_TRUE(builtin.discovery_config.m_DiscoveryServers.empty());
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(builtin.metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_EQ(rtps::IPLocator::ip_to_string(*builtin.metatrafficUnicastLocatorList.begin()), "10.0.0.2");
  std::vector<std::string> peers;
  for (const auto& l : builtin.initialPeersList) peers.push_back(rtps::IPLocator::ip_to_string(l));
  EXPECT_EQ(peers, (std::vector<std::string>{"10.0.0.1", "10.0.0.2"}));
}

}  // namespace
}  // namespace pf::dds
