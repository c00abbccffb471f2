// pf-mocap's configuration: what a lab writes for its system, and the mistakes it is told about.
#include "mocap/mocap_config.hpp"

#include <gtest/gtest.h>

#include "mocap/source_factory.hpp"
#include "test_files.hpp"

namespace pf::mocap {
namespace {

std::string refusal(const std::string& yaml) {
  try {
    parse_mocap_config(yaml, "mocap.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(MocapConfig, ShippedFileLoads) {
  const auto c = load_mocap_config(pf::test::source("services/mocap/mocap.yaml"));
  EXPECT_EQ(c.type, "sim");
  EXPECT_EQ(c.natnet.command_port, 1510);
  EXPECT_EQ(c.vrpn.port, 3883);
  ASSERT_EQ(c.bodies.size(), 1u);
  EXPECT_EQ(c.bodies[0].name, "vehicle1");
}

TEST(MocapConfig, ALabsNatNetSetup) {
  const auto c = parse_mocap_config(
      "type: natnet\naxes: y-up\nbodies:\n  - {name: cf1, vehicle: 1}\n  - {name: cf2, vehicle: 2}\n"
      "natnet: {server: 127.0.0.1, command_port: 1510}\n",
      "mocap.yaml");
  EXPECT_EQ(c.type, "natnet");
  EXPECT_EQ(c.axes, "y-up");
  ASSERT_EQ(c.bodies.size(), 2u);
  EXPECT_EQ(c.bodies[1].vehicle_id, 2u);
}

TEST(MocapConfig, ALockstepPromiseIsAFrameCountWithinBounds) {
  EXPECT_EQ(load_mocap_config(pf::test::source("services/mocap/mocap.yaml")).sim.lockstep_promise_frames,
            100u);
  EXPECT_EQ(
      parse_mocap_config("sim: {lockstep_promise_frames: 0}\n", "mocap.yaml").sim.lockstep_promise_frames,
      0u);
  std::string m = refusal("sim: {lockstep_promise_frames: 2000000}\n");
  EXPECT_NE(m.find("sim.lockstep_promise_frames"), std::string::npos) << m;
  EXPECT_NE(m.find("at most 1000000"), std::string::npos) << m;
  m = refusal("sim: {lockstep_promise_frames: -3}\n");
  EXPECT_NE(m.find("sim.lockstep_promise_frames"), std::string::npos) << m;
}

TEST(MocapConfig, TheOldBackendKeyStillReads) {
  EXPECT_EQ(parse_mocap_config("backend: sim\n", "mocap.yaml").type, "sim");
  EXPECT_NE(refusal("backend: sim\ntype: sim\n").find("not both"), std::string::npos);
}

TEST(MocapConfig, BadInputIsRefusedWithFileAndKey) {
  std::string m = refusal("type: optitrack\n");
  EXPECT_NE(m.find("mocap.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("type"), std::string::npos) << m;
  EXPECT_NE(m.find("optitrack"), std::string::npos) << m;
  m = refusal("natnet: {command_port: 70000}\n");
  EXPECT_NE(m.find("natnet.command_port"), std::string::npos) << m;
  m = refusal("vrpn: {port: 38.83}\n");
  EXPECT_NE(m.find("vrpn.port"), std::string::npos) << m;
  m = refusal("vrpn: {port: 0}\n");
  EXPECT_NE(m.find("vrpn.port"), std::string::npos) << m;
  m = refusal("axes: x-up\n");
  EXPECT_NE(m.find("axes"), std::string::npos) << m;
  m = refusal("bodies:\n  - {vehicle: 1}\n");
  EXPECT_NE(m.find("name"), std::string::npos) << m;
  m = refusal("natnet: {sever: 10.0.0.1}\n");
  EXPECT_NE(m.find("sever"), std::string::npos) << m;
  m = refusal("lockstep_node: ''\n");
  EXPECT_NE(m.find("lockstep_node"), std::string::npos) << m;
  EXPECT_NE(m.find("1 to 64 characters"), std::string::npos) << m;
}

TEST(MocapConfig, ASecondSimulatedMocapNamesItsLockstepNode) {
  EXPECT_EQ(parse_mocap_config("type: sim\n", "mocap.yaml").lockstep_node, "mocap");
  EXPECT_EQ(parse_mocap_config("lockstep_node: mocap2\n", "mocap.yaml").lockstep_node, "mocap2");
}

TEST(SourceFactory, MockIsAlwaysBuiltAndSimIsNotASource) {
  MocapConfig c;
  c.type = "mock";
  c.bodies = {{"cf1", 1}};
  auto source = make_source(c);
  EXPECT_STREQ(source->type(), "mock");
  EXPECT_EQ(source->announced_bodies(), std::vector<std::string>{"cf1"});
  c.type = "sim";
  EXPECT_THROW(make_source(c), std::invalid_argument);
}

}  // namespace
}  // namespace pf::mocap
