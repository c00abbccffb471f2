#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/yaml_config.hpp"
#include "px4_emulator/emulator_config.hpp"

using namespace pf::px4emu;

namespace {
std::string write_temp(const std::string& text) {
  const auto path =
      std::filesystem::temp_directory_path() /
      ("px4_emulator_config_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
       ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}
}  // namespace

TEST(Px4EmulatorConfig, ShippedFileLoadsWithTheDefaults) {
  const EmulatorConfig c = load_emulator_config(PF_PX4_EMULATOR_YAML);
  const EmulatorConfig d;
  EXPECT_EQ(c.release, Release::V1_15);
  EXPECT_DOUBLE_EQ(c.commander.com_of_loss_t_s, 1.0);
  EXPECT_DOUBLE_EQ(c.rate_hz, 500.0);
  EXPECT_DOUBLE_EQ(c.status_rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(c.sim.vehicle.mass_kg, 0.4306);
  EXPECT_DOUBLE_EQ(c.sim.vehicle.inertia_diag.z(), 3.51779e-3);
  EXPECT_DOUBLE_EQ(c.sim.airframe.rotor_max_thrust_n, d.sim.airframe.rotor_max_thrust_n);
  EXPECT_EQ(c.commander.failsafe_action, FailsafeAction::Land);
  EXPECT_EQ(c.commander.system_id, 1);
}

TEST(Px4EmulatorConfig, ErrorsNameFileAndKey) {
  const std::string bad = write_temp("params: {COM_OF_LOSS_T: -1}\n");
  try {
    load_emulator_config(bad);
    FAIL() << "accepted a negative COM_OF_LOSS_T";
  } catch (const pf::config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(bad), std::string::npos) << what;
    EXPECT_NE(what.find("params.COM_OF_LOSS_T"), std::string::npos) << what;
  }
  const std::string typo = write_temp("rates: {rate_hzz: 100}\n");
  EXPECT_THROW(load_emulator_config(typo), pf::config::ConfigError);
  const std::string below = write_temp("initial: {position_ned: [0, 0, 1]}\n");
  EXPECT_THROW(load_emulator_config(below), pf::config::ConfigError);
  const std::string release = write_temp("release: v1.16\n");
  EXPECT_THROW(load_emulator_config(release), pf::config::ConfigError);
  std::filesystem::remove(bad);
  std::filesystem::remove(typo);
  std::filesystem::remove(below);
  std::filesystem::remove(release);
}
