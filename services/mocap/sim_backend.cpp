#include "mocap/sim_backend.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "lockstep/lookahead.hpp"
#include "support/clock_qos.hpp"
#include "support/lockstep_ack.hpp"
#include "support/msg_convert.hpp"

namespace pf::mocap {
namespace {
constexpr uint64_t kDropoutStream = 3;
}

SimBackend::SimBackend(dds::Participant& participant, const MocapConfig& config, uint32_t vehicle,
                       uint64_t period_ns)
    : config_(config),
      vehicle_(vehicle),
      period_ns_(period_ns),
      model_(sim::noise_by_name(config.sim.noise), config.sim.seed),
      dropout_rng_(sim::stream_seed(config.sim.seed, kDropoutStream)),
      frames_(period_ns),
      fault_(service::parse_lockstep_fault(config.fault, config.clock == service::ClockMode::Lockstep,
                                           {"stop", "freeze", "untracked"})) {
  const auto qos = service::qos_set(config_.clock);
  truth_reader_ = participant.make_reader<pf::msg::SimTruthPubSubType>(
      dds::kSimTruth,
      [this](const pf::msg::SimTruth& t) {
        if (t.vehicle_id() == vehicle_) events_.push(t);
      },
      qos);
  if (config_.clock == service::ClockMode::Lockstep) {
    clock_reader_ = participant.make_reader<pf::msg::LockstepClockPubSubType>(
        dds::kLockstepClock, [this](const pf::msg::LockstepClock& c) {
          if (c.vehicle_id() == vehicle_) events_.push(c);
        });
    ack_writer_ = participant.make_writer<pf::msg::LockstepAckPubSubType>(dds::kLockstepAck);
  }
}

void SimBackend::ack(uint64_t step, uint64_t stamp_ns, uint64_t published) {
  // A pose goes out when the truth of a frame time arrives latency_s later (on_truth): the next
  // one, whatever dropouts and faults make of it, no earlier than the next such arrival.
  const uint64_t latency_ns = static_cast<uint64_t>(std::llround(config_.sim.latency_s * 1e9));
  service::send_ack(ack_writer_, vehicle_, config_.lockstep_node, step, published,
                    lockstep::next_on_grid(stamp_ns, period_ns_, latency_ns), dds::kMocapPose);
}

void SimBackend::on_truth(const pf::msg::SimTruth& truth, PoseSink& sink) {
  if (truth.step() == last_truth_step_) return;  // a re-sent sample
  last_truth_step_ = truth.step();
  history_.push_back(truth);
  // Report the truth sampled latency_s ago; a fresh run has nothing that old yet.
  const uint64_t latency_ns = static_cast<uint64_t>(std::llround(config_.sim.latency_s * 1e9));
  while (!history_.empty() && history_.front().stamp_ns() + latency_ns < truth.stamp_ns())
    history_.pop_front();
  if (history_.empty() || history_.front().stamp_ns() + latency_ns != truth.stamp_ns()) return;
  const pf::msg::SimTruth& measured = history_.front();
  if (!frames_.due(measured.stamp_ns())) return;  // no frame time since the last frame
  frames_.take(measured.stamp_ns());
  ++frame_;
  const bool dropped = config_.sim.dropout_probability > 0.0 &&
                       0.5 * (dropout_rng_.next() + 1.0) < config_.sim.dropout_probability;
  if (dropped) return;
  sim::RigidBodyState s;
  s.position = service::to_eigen(measured.position());
  s.velocity = service::to_eigen(measured.velocity());
  s.orientation = service::to_eigen(measured.orientation());
  s.omega_body = service::to_eigen(measured.omega_body());
  const sim::PoseMeasurement m = model_.measure(s);
  MocapSample out;
  out.vehicle_id = vehicle_;
  out.stamp_ns = measured.stamp_ns();
  out.frame_number = frame_;
  out.position = m.position;
  out.orientation = m.orientation;
  out.velocity = m.velocity;
  if (fault_.active(out.stamp_ns)) {
    if (!fault_logged_)
      spdlog::warn("fault injected: poses {} from t = {:.3f} s", fault_.kind, out.stamp_ns * 1e-9);
    fault_logged_ = true;
    if (fault_.is("stop")) return;
    if (fault_.is("untracked")) out.tracking_valid = false;
    if (fault_.is("freeze")) {
      if (!frozen_) frozen_ = out;
      out.position = frozen_->position;
      out.orientation = frozen_->orientation;
      out.velocity = frozen_->velocity;
    }
  }
  sink.publish(out);
}

int SimBackend::run(PoseSink& sink) {
  const bool lockstep = config_.clock == service::ClockMode::Lockstep;
  constexpr uint64_t kNone = UINT64_MAX;
  uint64_t pending_sense = kNone;  // a sensing phase whose truth sample has not arrived yet
  uint64_t pending_stamp = 0;
  uint64_t acked_step = UINT64_MAX;
  uint64_t acked_stamp = 0;
  while (!dds::StopSignal::requested()) {
    auto event = events_.pop(std::chrono::milliseconds(200));
    if (!event) continue;
    if (auto* truth = std::get_if<pf::msg::SimTruth>(&*event)) {
      on_truth(*truth, sink);
    } else {
      const auto& clock = std::get<pf::msg::LockstepClock>(*event);
      if (clock.phase() == pf::msg::PHASE_END) {
        spdlog::info("lockstep run ended at step {}: {} poses published", clock.step(), sink.published());
        return 0;
      }
      if (clock.phase() != pf::msg::PHASE_SENSE || !service::asked(clock, config_.lockstep_node)) continue;
      if (clock.step() == acked_step) {
        ack(acked_step, acked_stamp, sink.published());  // the plant re-sent: answer again
        continue;
      }
      pending_sense = clock.step();
      pending_stamp = clock.stamp_ns();
    }
    if (lockstep && pending_sense != kNone && last_truth_step_ == pending_sense) {
      acked_step = pending_sense;
      acked_stamp = pending_stamp;
      ack(acked_step, acked_stamp, sink.published());
      pending_sense = kNone;
    }
  }
  return 0;
}

}  // namespace pf::mocap
