// pf-px4-bridge's config: the shipped file loads, and every airframe constant is required and
// positive, refused at start with the file and the key.
#include "px4_bridge/bridge_config.hpp"

#include <gtest/gtest.h>

#include "config/yaml_config.hpp"
#include "test_files.hpp"

namespace pf::px4_bridge {
namespace {

std::string error_of(const std::string& yaml) {
  const auto dir = test::fresh_dir("px4_bridge_config");
  const auto path = dir / "bridge.yaml";
  test::write_file(path, yaml);
  try {
    load_bridge_config(path.string());
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Px4BridgeConfig, ShippedFileLoads) {
  const auto c = load_bridge_config(test::source("services/px4_bridge/px4_bridge.yaml"));
  EXPECT_EQ(c.release, "v1.15");
  EXPECT_DOUBLE_EQ(c.airframe.arm_length_m, 0.18);
  EXPECT_DOUBLE_EQ(c.offboard.heartbeat_period_s, 0.05);
  EXPECT_EQ(c.offboard.failsafe, px4::FailsafeAction::Land);
}

TEST(Px4BridgeConfig, MissingOrNonPositiveAirframeConstantIsRefusedNamingTheKey) {
  const std::string full =
      "airframe: {arm_length_m: 0.18, max_thrust_per_rotor_n: 2.5, yaw_moment_ratio_m: 0.016}\n";
  EXPECT_EQ(error_of(full), "");
  auto e = error_of("airframe: {arm_length_m: 0.18, max_thrust_per_rotor_n: 2.5}\n");
  EXPECT_NE(e.find("bridge.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("yaw_moment_ratio_m"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  e = error_of("airframe: {arm_length_m: 0, max_thrust_per_rotor_n: 2.5, yaw_moment_ratio_m: 0.016}\n");
  EXPECT_NE(e.find("arm_length_m"), std::string::npos) << e;
  e = error_of("airframe: {arm_length_m: 0.18, max_thrust_per_rotor_n: -2.5, yaw_moment_ratio_m: 0.016}\n");
  EXPECT_NE(e.find("max_thrust_per_rotor_n"), std::string::npos) << e;
  e = error_of("release: v1.15\n");
  EXPECT_NE(e.find("airframe"), std::string::npos) << e;
  e = error_of(full + "release: v9\n");
  EXPECT_NE(e.find("unknown PX4 release 'v9'"), std::string::npos) << e;
  e = error_of(full + "offboard: {failsafe: panic}\n");
  EXPECT_NE(e.find("failsafe"), std::string::npos) << e;
  EXPECT_THROW(load_bridge_config(""), config::ConfigError);
}

}  // namespace
}  // namespace pf::px4_bridge
