#include <gtest/gtest.h>

#include "mission/mission.hpp"

using namespace pf;

namespace {
std::string error_of(const std::string& yaml) {
  try {
    mission::parse_mission(yaml, "m.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Mission, ShippedSquareIsThePapers) {
  const auto m = mission::load_mission("square");
  ASSERT_EQ(m.waypoints.size(), 5u);
  EXPECT_EQ(m.duration_s, 25.0);
  EXPECT_EQ(m.reference_at(0).position, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(m.reference_at(4'999'999'999ull).position, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(m.reference_at(5'000'000'000ull).position, Eigen::Vector3d(1, 0, 1));
  EXPECT_EQ(m.reference_at(12'000'000'000ull).position, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(m.final_reference().position, Eigen::Vector3d(0, 0, 1));
}

TEST(Mission, RefusesBadFilesWithKeyAndReason) {
  EXPECT_NE(error_of("waypoints: [{t: 0, position: [0, .nan, 1]}]").find("m.yaml: waypoints[0].position[1]: expected a finite number"),
            std::string::npos);
  EXPECT_NE(error_of("waypoints: [{t: 0, position: [0, 0, 1], speed: 3}]").find("waypoints[0].speed: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("waypoints: [{t: 0, position: [0, 0, 5000]}]").find("waypoints[0].position[2]: value 5000 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of("waypoints: [{t: 2, position: [0, 0, 1]}, {t: 1, position: [0, 0, 1]}]").find("waypoints[1]: t must be later"),
            std::string::npos);
  EXPECT_NE(error_of("waypoints: []").find("non-empty list"), std::string::npos);
  EXPECT_NE(error_of("waypoint: []").find("unknown key"), std::string::npos);
  EXPECT_NE(error_of("waypoints: [{t: 0}]").find("waypoints[0].position: required key is missing"), std::string::npos);
  EXPECT_NE(error_of("waypoints: [{t: -1, position: [0, 0, 1]}]").find("waypoints[0].t"), std::string::npos);
}

TEST(Mission, YawAndVelocityAreRead) {
  const auto m = mission::parse_mission("waypoints: [{t: 0, position: [0, 0, 1], velocity: [0.5, 0, 0], yaw_deg: 90}]", "m");
  EXPECT_NEAR(m.waypoints[0].reference.yaw, M_PI / 2, 1e-15);
  EXPECT_EQ(m.waypoints[0].reference.velocity.x(), 0.5);
}
