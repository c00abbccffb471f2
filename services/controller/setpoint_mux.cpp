#include "controller/setpoint_mux.hpp"

#include <cmath>
#include <numbers>

namespace pf::controller {
namespace {
double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}
bool same(const control::Reference& a, const control::Reference& b) {
  return a.position == b.position && a.velocity == b.velocity && a.yaw == b.yaw;
}
}  // namespace

SetpointMux::SetpointMux(HandoverLimits limits, uint64_t freshness_ns)
    : limits_(limits), freshness_ns_(freshness_ns) {}

void SetpointMux::offer(const std::string& source, uint8_t priority, bool released,
                        const control::Reference& reference, uint64_t now_ns) {
  claims_[source] = Claim{priority, released, reference, now_ns};
  if (has_owner_ && source == owner_) ++version_;
}

uint64_t SetpointMux::owner_received_ns() const {
  if (!has_owner_) return 0;
  const auto it = claims_.find(owner_);
  return it == claims_.end() ? 0 : it->second.received_ns;
}

const std::string* SetpointMux::choose_owner(uint64_t now_ns) const {
  const std::string* best = nullptr;
  int best_priority = -1;
  for (const auto& [source, claim] : claims_) {
    const bool fresh = now_ns < claim.received_ns || now_ns - claim.received_ns <= freshness_ns_;
    if (claim.released || !fresh) continue;
    // A tie keeps the owner it has: two equal sources must not take turns.
    if (claim.priority > best_priority ||
        (claim.priority == best_priority && has_owner_ && source == owner_)) {
      best = &source;
      best_priority = claim.priority;
    }
  }
  // Nobody claims any more: the last set-point holds (the controller's own timeout judges it).
  if (best_priority < 0) return has_owner_ ? &owner_ : nullptr;
  return best;
}

std::optional<control::Reference> SetpointMux::update(uint64_t now_ns) {
  const double dt = last_update_ns_ && now_ns > *last_update_ns_ ? (now_ns - *last_update_ns_) * 1e-9 : 0.0;
  last_update_ns_ = now_ns;
  const auto owner = choose_owner(now_ns);
  if (!owner) return output_;
  if (!has_owner_ || *owner != owner_) {
    if (output_) {
      handover_ = true;
      ++handovers_;
    }
    owner_ = *owner;
    has_owner_ = true;
    ++version_;
  }
  const control::Reference& target = claims_.at(owner_).reference;
  if (!output_) {
    output_ = target;
    ++version_;
  } else if (handover_) {
    const control::Reference before = *output_;
    slew(target, dt);
    if (!same(before, *output_)) ++version_;
  } else if (!same(*output_, target)) {
    output_ = target;
    ++version_;
  }
  return output_;
}

void SetpointMux::slew(const control::Reference& target, double dt) {
  control::Reference& out = *output_;
  const double speed = limits_.speed_mps + target.velocity.norm();
  const Eigen::Vector3d to_target = target.position - out.position;
  const double distance = to_target.norm();
  const double step = speed * dt;
  bool position_reached = false;
  if (distance <= step) {
    out.position = target.position;
    position_reached = true;
  } else {
    out.position += to_target * (step / distance);
  }
  const double yaw_error = wrap_angle(target.yaw - out.yaw);
  const double yaw_step = limits_.yaw_rate_rad_s * dt;
  const bool yaw_reached = std::abs(yaw_error) <= yaw_step;
  out.yaw = yaw_reached ? target.yaw : wrap_angle(out.yaw + std::copysign(yaw_step, yaw_error));
  // The feed-forward is the slew's own motion, so the position loop is not dragged behind it.
  out.velocity = position_reached ? target.velocity : Eigen::Vector3d(to_target * (speed / distance));
  if (position_reached && yaw_reached) {
    out = target;
    handover_ = false;
  }
}

}  // namespace pf::controller
