#pragma once
// Seeded measurement models: what a mocap system and an IMU report of the true state. The noise is
// the paper's robustness test: additive uniform noise of +-0.5 m on position, and +-5 % on
// orientation, translational and rotational velocity (read here as a multiplicative factor
// (1 + u), u uniform in [-0.05, 0.05], on each component; orientation renormalised).
#include <cstdint>

#include "sim/quadrotor.hpp"

namespace pf::sim {

struct NoiseConfig {
  double position_m = 0.0;        // half-width of additive uniform noise [m]
  double velocity_frac = 0.0;     // half-width of multiplicative noise on each velocity component
  double orientation_frac = 0.0;  // ... on each quaternion component
  double omega_frac = 0.0;        // ... on each body-rate component
  static NoiseConfig none() { return {}; }
  static NoiseConfig paper() { return {0.5, 0.05, 0.05, 0.05}; }
  bool any() const { return position_m != 0.0 || velocity_frac != 0.0 || orientation_frac != 0.0 || omega_frac != 0.0; }
};
NoiseConfig noise_by_name(const std::string& name);  // "none" | "paper"

// Uniform numbers in [-1, 1] from splitmix64: a fixed, documented generator, so a seed gives the
// same sequence in every process and with every standard library.
class UniformNoise {
 public:
  explicit UniformNoise(uint64_t seed) : state_(seed) {}
  double next();

 private:
  uint64_t state_;
};

// Independent streams for independent sensors, derived from one user seed.
uint64_t stream_seed(uint64_t seed, uint64_t stream);
constexpr uint64_t kMocapStream = 1;
constexpr uint64_t kImuStream = 2;

struct PoseMeasurement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

struct ImuMeasurement {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();
};

class MocapMeasurementModel {
 public:
  MocapMeasurementModel(const NoiseConfig& noise, uint64_t seed);
  PoseMeasurement measure(const RigidBodyState& truth);

 private:
  NoiseConfig noise_;
  UniformNoise rng_;
};

class ImuMeasurementModel {
 public:
  ImuMeasurementModel(const NoiseConfig& noise, uint64_t seed);
  ImuMeasurement measure(const RigidBodyState& truth);

 private:
  NoiseConfig noise_;
  UniformNoise rng_;
};

}  // namespace pf::sim
