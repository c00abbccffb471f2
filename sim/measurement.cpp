#include "sim/measurement.hpp"

#include <stdexcept>

namespace pf::sim {
namespace {

uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

Eigen::Quaterniond perturb(const Eigen::Quaterniond& q, double frac, UniformNoise& rng) {
  if (frac == 0.0) return q;
  const double w = q.w() * (1.0 + frac * rng.next());
  const double x = q.x() * (1.0 + frac * rng.next());
  const double y = q.y() * (1.0 + frac * rng.next());
  const double z = q.z() * (1.0 + frac * rng.next());
  return Eigen::Quaterniond(w, x, y, z).normalized();
}

Eigen::Vector3d scale_noise(const Eigen::Vector3d& v, double frac, UniformNoise& rng) {
  if (frac == 0.0) return v;
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = v[i] * (1.0 + frac * rng.next());
  return out;
}

}  // namespace

NoiseConfig noise_by_name(const std::string& name) {
  if (name == "none") return NoiseConfig::none();
  if (name == "paper") return NoiseConfig::paper();
  throw std::invalid_argument("unknown noise model '" + name + "' (expected none or paper)");
}

double UniformNoise::next() {
  const uint64_t bits = splitmix64(state_) >> 11;        // 53 random bits
  return static_cast<double>(bits) * 0x1.0p-52 - 1.0;    // [-1, 1)
}

uint64_t stream_seed(uint64_t seed, uint64_t stream) {
  uint64_t s = seed ^ (stream * 0xD1B54A32D192ED03ull);
  return splitmix64(s);
}

MocapMeasurementModel::MocapMeasurementModel(const NoiseConfig& noise, uint64_t seed)
    : noise_(noise), rng_(stream_seed(seed, kMocapStream)) {}

PoseMeasurement MocapMeasurementModel::measure(const RigidBodyState& truth) {
  PoseMeasurement m;
  m.position = truth.position;
  if (noise_.position_m != 0.0) {
    for (int i = 0; i < 3; ++i) m.position[i] += noise_.position_m * rng_.next();
  }
  m.orientation = perturb(truth.orientation, noise_.orientation_frac, rng_);
  m.velocity = scale_noise(truth.velocity, noise_.velocity_frac, rng_);
  return m;
}

ImuMeasurementModel::ImuMeasurementModel(const NoiseConfig& noise, uint64_t seed)
    : noise_(noise), rng_(stream_seed(seed, kImuStream)) {}

ImuMeasurement ImuMeasurementModel::measure(const RigidBodyState& truth) {
  ImuMeasurement m;
  m.orientation = perturb(truth.orientation, noise_.orientation_frac, rng_);
  m.omega_body = scale_noise(truth.omega_body, noise_.omega_frac, rng_);
  return m;
}

}  // namespace pf::sim
