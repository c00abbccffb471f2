#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "control/pbc_config.hpp"

using namespace pf;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("pf_config_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::string& yaml) {
  const std::string path = write_temp("p.yaml", yaml);
  try {
    control::load_profile_file(path);
  } catch (const config::ConfigError& e) {
    std::filesystem::remove(path);
    return e.what();
  }
  std::filesystem::remove(path);
  return "";
}
}  // namespace

TEST(Profiles, ShippedProfilesLoad) {
  const auto paper = control::load_profile("paper");
  EXPECT_EQ(paper.pbc.gains.k_pr.x(), 50.0);
  EXPECT_EQ(paper.pbc.gains.k_vr.y(), 10.0);
  EXPECT_FALSE(paper.pbc.limits.enabled);
  EXPECT_EQ(paper.attitude_rate_hz, 4000.0);
  const auto lab = control::load_profile("lab");
  EXPECT_TRUE(lab.pbc.limits.enabled);
  EXPECT_EQ(lab.position_rate_hz, 100.0);
  EXPECT_LT(lab.pbc.gains.k_vr.y() / lab.pbc.inertia_diag.y() / lab.attitude_rate_hz, 2.0);  // sampled-data margin
}

TEST(Profiles, UnknownKeyNamesFileAndKeyPath) {
  const std::string e = error_of("gains: {k_pt: 5, kvr: 3}\n");
  EXPECT_NE(e.find("p.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("gains.kvr"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(Profiles, BadValuesAreRefusedWithTheReason) {
  EXPECT_NE(error_of("gains: {k_pr: .nan}\n").find("gains.k_pr: expected a finite number"), std::string::npos);
  EXPECT_NE(error_of("gains: {k_pr: [1, 2]}\n").find("gains.k_pr: expected one number or a list of 3"), std::string::npos);
  EXPECT_NE(error_of("gains: {k_vr: abc}\n").find("gains.k_vr: expected a number"), std::string::npos);
  EXPECT_NE(error_of("gains: {k_vr: -1}\n").find("out of range"), std::string::npos);
  EXPECT_NE(error_of("vehicle: {mass_kg: 0}\n").find("vehicle.mass_kg"), std::string::npos);
  EXPECT_NE(error_of("omega_desired: sometimes\n").find("omega_desired: 'sometimes' is not one of"), std::string::npos);
  EXPECT_NE(error_of("gains: {k_pt: 5\n").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(error_of("limits: {min_thrust_n: 5, max_thrust_n: 2}\n").find("min_thrust_n exceeds"), std::string::npos);
}

TEST(Profiles, OverlayKeepsDefaultsForAbsentKeys) {
  const std::string path = write_temp("o.yaml", "gains: {k_pr: [1, 2, 3]}\n");
  const auto p = control::load_profile_file(path);
  std::filesystem::remove(path);
  EXPECT_EQ(p.pbc.gains.k_pr, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(p.pbc.gains.k_pt.x(), 5.0);
}

TEST(Profiles, MissingFileIsNamed) {
  try {
    control::load_profile("/nonexistent/profile.yaml");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profile.yaml"), std::string::npos);
  }
}
