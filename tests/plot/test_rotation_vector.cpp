#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plot/flight_plots.hpp"

namespace pf::plot {
namespace {

constexpr double kTolerance = 1e-12;

void expect_vector_near(const std::array<double, 3>& actual, double x, double y, double z) {
  EXPECT_NEAR(actual[0], x, kTolerance);
  EXPECT_NEAR(actual[1], y, kTolerance);
  EXPECT_NEAR(actual[2], z, kTolerance);
}

TEST(RotationVector, QuarterTurnAboutXIsHalfPiAlongX) {
  const double h = std::sqrt(0.5);
  expect_vector_near(rotation_vector(h, h, 0.0, 0.0), std::numbers::pi / 2.0, 0.0, 0.0);
}

TEST(RotationVector, NegatedQuaternionGivesTheSameShortWayVector) {
  const double h = std::sqrt(0.5);
  expect_vector_near(rotation_vector(-h, -h, -0.0, -0.0), std::numbers::pi / 2.0, 0.0, 0.0);
}

TEST(RotationVector, IdentityIsZero) {
  expect_vector_near(rotation_vector(1.0, 0.0, 0.0, 0.0), 0.0, 0.0, 0.0);
  expect_vector_near(rotation_vector(-1.0, 0.0, 0.0, 0.0), 0.0, 0.0, 0.0);
}

TEST(RotationVector, HalfTurnAboutZHasLengthPi) {
  expect_vector_near(rotation_vector(0.0, 0.0, 0.0, 1.0), 0.0, 0.0, std::numbers::pi);
}

TEST(RotationVector, ArbitraryAxisAndAngleRoundTrip) {
  const double angle = 2.5;
  const double ax = 1.0 / std::sqrt(14.0), ay = 2.0 / std::sqrt(14.0), az = -3.0 / std::sqrt(14.0);
  const double s = std::sin(angle / 2.0);
  expect_vector_near(rotation_vector(std::cos(angle / 2.0), s * ax, s * ay, s * az),
                     angle * ax, angle * ay, angle * az);
}

TEST(RotationVector, TinyAngleKeepsPrecision) {
  // acos(w) would lose about half the digits here; the result must stay accurate.
  const double angle = 1e-9;
  const auto r = rotation_vector(std::cos(angle / 2.0), 0.0, std::sin(angle / 2.0), 0.0);
  EXPECT_NEAR(r[1], angle, 1e-20);
  EXPECT_EQ(r[0], 0.0);
  EXPECT_EQ(r[2], 0.0);
}

}  // namespace
}  // namespace pf::plot
