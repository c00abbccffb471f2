#include "sim/plant.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace pf::sim {
namespace {

// Slack for a start "on" the plane computed as a sum that lands a rounding error above it.
constexpr double kRestingTolerance_m = 1e-12;

}  // namespace

Plant::Plant(const PlantConfig& config, const RigidBodyState& initial) : config_(config), state_(initial) {
  if (config_.substeps == 0) throw std::invalid_argument("plant substeps must be at least 1");
  const GroundConfig& g = config_.ground;
  if (g.enabled && state_.position.z() <= g.height_m + kRestingTolerance_m && state_.velocity.isZero(0.0)) {
    on_ground_ = true;
    // Only a start beneath the plane moves: one on it (or within the tolerance) must integrate
    // exactly as it would without a ground.
    if (state_.position.z() < g.height_m) state_.position.z() = g.height_m;
    state_.omega_body.setZero();
  }
}

StepReport Plant::step(const ActuatorInput& input, double dt) {
  StepReport report;
  if (diverged()) return report;
  applied_ = saturate(input, config_.limits);
  const double h = dt / config_.substeps;
  const QuadrotorParams& p = config_.vehicle;
  const GroundConfig& ground = config_.ground;
  if (!ground.enabled) {
    for (uint32_t s = 0; s < config_.substeps; ++s) state_ = rk4_step(state_, applied_, p, h);
  } else {
    const double weight_n = p.mass_kg * p.gravity;
    for (uint32_t s = 0; s < config_.substeps; ++s) {
      if (on_ground_) {
        const double lift_n = (state_.orientation * Eigen::Vector3d(0.0, 0.0, applied_.thrust)).z();
        if (lift_n <= weight_n) continue;
        on_ground_ = false;
        report.lifted_off = true;
      }
      const RigidBodyState next = rk4_step(state_, applied_, p, h);
      if (next.position.z() < ground.height_m && next.velocity.z() < 0.0) {
        // A blown-up state that happens to hit the ground must not be reset into a quiet landing.
        if (std::string why = sim::divergence_reason(next); !why.empty()) {
          state_ = next;
          divergence_reason_ = std::move(why);
          return report;
        }
        const double speed = -next.velocity.z();
        state_.position = Eigen::Vector3d(next.position.x(), next.position.y(), ground.height_m);
        state_.velocity.setZero();
        state_.orientation = next.orientation;
        state_.omega_body.setZero();
        on_ground_ = true;
        ++touchdowns_;
        last_touchdown_speed_mps_ = speed;
        max_touchdown_speed_mps_ = std::max(max_touchdown_speed_mps_, speed);
        report.touched_down = true;
        report.touchdown_speed_mps = speed;
      } else {
        state_ = next;
      }
    }
  }
  divergence_reason_ = sim::divergence_reason(state_);
  return report;
}

}  // namespace pf::sim
