#include "setpoint/setpoint_node.hpp"

#include <spdlog/spdlog.h>

#include <optional>

#include "lockstep/lookahead.hpp"
#include "support/clock_qos.hpp"
#include "support/lockstep_ack.hpp"
#include "support/msg_convert.hpp"

namespace pf::setpoint {

SetpointNode::SetpointNode(dds::Participant& participant, uint32_t vehicle, SetpointSource& source,
                           SetpointNodeConfig config)
    : vehicle_(vehicle),
      source_(source),
      config_(config),
      fault_(service::parse_lockstep_fault(config.fault, config.clock == service::ClockMode::Lockstep,
                                           {"stop"})) {
  writer_ =
      participant.make_writer<pf::msg::SetpointPubSubType>(dds::kSetpoint, service::qos_set(config_.clock));
  if (config_.clock == service::ClockMode::Lockstep) {
    ack_writer_ = participant.make_writer<pf::msg::LockstepAckPubSubType>(dds::kLockstepAck);
    clock_reader_ = participant.make_reader<pf::msg::LockstepClockPubSubType>(
        dds::kLockstepClock, [this](const pf::msg::LockstepClock& c) {
          // Only the clocks this node answers wake its thread: at 4 kHz with a mocap asked every
          // step, the others would each cost a wake-up and a context switch for nothing.
          if (c.vehicle_id() != vehicle_) return;
          if (c.phase() == pf::msg::PHASE_END ||
              (c.phase() == pf::msg::PHASE_SENSE && service::asked(c, config_.lockstep_node)))
            clocks_.push(c);
        });
  }
}

void SetpointNode::publish(const control::Reference& r, uint64_t stamp_ns) {
  if (fault_.active(stamp_ns)) {
    if (!fault_logged_) spdlog::warn("fault injected: set-points stopped at t = {:.3f} s", stamp_ns * 1e-9);
    fault_logged_ = true;
    return;
  }
  pf::msg::Setpoint m;
  m.vehicle_id(vehicle_);
  m.source(config_.source_name);
  m.priority(static_cast<uint8_t>(config_.priority));
  m.stamp_ns(stamp_ns);
  m.seq(published_);
  m.position(service::to_array(r.position));
  m.velocity(service::to_array(r.velocity));
  m.yaw(r.yaw);
  if (writer_.write(m)) ++published_;
  spdlog::debug("set-point {} at t = {} ns: ({}, {}, {})", published_, stamp_ns, r.position.x(),
                r.position.y(), r.position.z());
}

int SetpointNode::run() {
  return config_.clock == service::ClockMode::Lockstep ? run_lockstep() : run_realtime();
}

int SetpointNode::run_lockstep() {
  uint64_t acked_step = UINT64_MAX;
  uint64_t next_publish_ns = pf::msg::LOOKAHEAD_ANY_STEP;
  const uint64_t republish_ns = static_cast<uint64_t>(config_.republish_period_s * 1e9);
  std::optional<uint64_t> last_sent;
  while (!dds::StopSignal::requested()) {
    auto clock = clocks_.pop(std::chrono::milliseconds(200));
    if (!clock) continue;
    if (clock->phase() == pf::msg::PHASE_END) {
      spdlog::info("lockstep run ended at step {}: {} set-points published", clock->step(), published_);
      return 0;
    }
    if (clock->phase() != pf::msg::PHASE_SENSE || !service::asked(*clock, config_.lockstep_node)) continue;
    if (clock->step() != acked_step) {
      const uint64_t now = clock->stamp_ns();
      if (auto changed = source_.poll(now)) {
        publish(*changed, now);
        last_sent = now;
      } else if (republish_ns > 0 && last_sent && now - *last_sent >= republish_ns) {
        publish(source_.current(), now);
        last_sent = now;
      }
      acked_step = clock->step();
      // The next waypoint or the next re-publication, whichever comes first.
      std::optional<uint64_t> republish;
      if (republish_ns > 0 && last_sent) republish = *last_sent + republish_ns;
      next_publish_ns =
          lockstep::earliest(source_.next_change_after(now).value_or(lockstep::kNever), republish);
    }
    service::send_ack(ack_writer_, vehicle_, config_.lockstep_node, acked_step, published_, next_publish_ns,
                      dds::kSetpoint);
  }
  return 0;
}

int SetpointNode::run_realtime() {
  const uint64_t start = service::monotonic_ns();
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / config_.rate_hz));
  const uint64_t republish_ns = static_cast<uint64_t>(config_.republish_period_s * 1e9);
  uint64_t last_sent = 0;
  auto next = std::chrono::steady_clock::now();
  while (!dds::StopSignal::requested()) {
    const uint64_t now = service::monotonic_ns();
    if (auto changed = source_.poll(now - start)) {
      publish(*changed, service::wall_clock_ns());
      last_sent = now;
    } else if (republish_ns > 0 && now - last_sent >= republish_ns) {
      publish(source_.current(), service::wall_clock_ns());
      last_sent = now;
    }
    next += period;
    if (dds::StopSignal::wait_for(next - std::chrono::steady_clock::now())) break;
  }
  return 0;
}

}  // namespace pf::setpoint
