#include "mocap/sim_backend.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <thread>

#include "control/pbc_config.hpp"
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
                                           {"stop", "freeze", "untracked", "exit"})) {
  const auto qos = service::qos_set(config_.clock);
  // In lockstep a pose without latency is measured at the very step it goes out, which is a step
  // this sensor answers, asked or volunteering: the plant's copy of those steps' truth is all it
  // needs, and the steps between frames do not wake it. With latency it measures the truth of an
  // earlier step, which that copy need not hold; framing every step, it would only make the
  // plant write each truth twice. Either topic gives the same poses.
  const auto skips_steps = [&] {
    const double step_hz = control::load_profile(config_.profile).attitude_rate_hz;
    return static_cast<double>(period_ns) * step_hz > 1e9 * 1.000001;
  };
  const bool at_answered_steps =
      config_.clock == service::ClockMode::Lockstep && config_.sim.latency_s == 0.0 && skips_steps();
  // Only a frame nothing can drop or delay is certain enough to promise; a crash (exit) is what
  // nobody foresees.
  if (config_.clock == service::ClockMode::Lockstep && config_.sim.latency_s == 0.0 &&
      config_.sim.dropout_probability == 0.0 && (fault_.kind.empty() || fault_.is("exit")))
    promise_frames_ = static_cast<uint32_t>(config_.sim.lockstep_promise_frames);
  // Lockstep never sleeps: the next truth sample comes once this sensor has answered.
  const bool naps = config_.clock == service::ClockMode::Realtime && config_.sim.sleep_between_frames;
  truth_reader_ = participant.make_reader<pf::msg::SimTruthPubSubType>(
      at_answered_steps ? dds::kLockstepTruth : dds::kSimTruth,
      [this, naps](const pf::msg::SimTruth& t) {
        if (t.vehicle_id() != vehicle_) return;
        std::chrono::nanoseconds sleep{0};
        dispatch_.run([&] {
          on_truth_sample(t);
          if (naps) sleep = nap_after(t);
        });
        // On the receive thread, outside the dispatch lock and touching nothing of this object:
        // the samples meanwhile wait in the socket.
        if (sleep > std::chrono::nanoseconds(0)) std::this_thread::sleep_for(sleep);
      },
      qos);
  if (config_.clock == service::ClockMode::Lockstep) {
    clock_reader_ = participant.make_reader<pf::msg::LockstepClockPubSubType>(
        dds::kLockstepClock, [this](const pf::msg::LockstepClock& c) {
          if (c.vehicle_id() == vehicle_) dispatch_.run([&] { on_clock(c); });
        });
    ack_writer_ = participant.make_writer<pf::msg::LockstepAckPubSubType>(dds::kLockstepAck);
  }
}

void SimBackend::ack(uint64_t step, uint64_t stamp_ns, uint64_t published) {
  // A pose goes out when the truth of a frame time arrives latency_s later (on_truth): the next
  // one, whatever dropouts and faults make of it, no earlier than the next such arrival.
  const uint64_t latency_ns = static_cast<uint64_t>(std::llround(config_.sim.latency_s * 1e9));
  declared_next_ns_ = lockstep::next_on_grid(stamp_ns, period_ns_, latency_ns);
  // The promise's frames follow frames_ (FrameSchedule) exactly: without latency its next frame
  // time after a step is the grid time declared here.
  const uint32_t promised = lookahead_ ? promise_frames_ : 0;
  frames_since_ack_ = 0;
  service::send_ack(ack_writer_, vehicle_, config_.lockstep_node, step, published, declared_next_ns_,
                    dds::kMocapPose, lookahead_, promised, promised > 0 ? period_ns_ : 0);
}

void SimBackend::volunteer(const pf::msg::SimTruth& truth) {
  // Every step the last ack named as one it may publish at is acked unasked once its truth is
  // in: the plant then sends no sensing phase for it. Only after a first (asked) ack, so the
  // plant knows, and only with lookahead: without it every step has a clock that asks.
  if (!lookahead_ || acked_step_ == kNoStep || acked_step_ == truth.step() ||
      truth.stamp_ns() < declared_next_ns_)
    return;
  if (promise_frames_ > 0 && ++frames_since_ack_ < promise_frames_) {
    // A promised frame: its pose is all its consumers wait for. The last one is acked below.
    declared_next_ns_ = lockstep::next_on_grid(truth.stamp_ns(), period_ns_, 0);
    return;
  }
  acked_step_ = truth.step();
  acked_stamp_ = truth.stamp_ns();
  ack(acked_step_, acked_stamp_, sink_->published());
}

std::chrono::nanoseconds SimBackend::nap_after(const pf::msg::SimTruth& truth) {
  // The next frame measures the truth of its frame time, which arrives latency_s later.
  const uint64_t latency_ns = static_cast<uint64_t>(std::llround(config_.sim.latency_s * 1e9));
  return nap_.after(truth.stamp_ns(), static_cast<int64_t>(service::monotonic_ns()),
                    frames_.next_ns() + latency_ns);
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

void SimBackend::on_truth_sample(const pf::msg::SimTruth& truth) {
  if (fault_.is("exit") && fault_.active(truth.stamp_ns())) {
    spdlog::warn("fault injected: exiting at the truth of t = {:.3f} s, as in a crash",
                 truth.stamp_ns() * 1e-9);
    spdlog::default_logger()->flush();
    std::_Exit(3);
  }
  if (sink_ == nullptr) {
    early_.emplace_back(truth);  // before run(): kept for it, a lockstep step waits on each
    return;
  }
  on_truth(truth, *sink_);
  answer_pending_sense();
  volunteer(truth);
}

void SimBackend::on_clock(const pf::msg::LockstepClock& clock) {
  if (sink_ == nullptr) {
    early_.emplace_back(clock);
    return;
  }
  lookahead_ = clock.lookahead();
  if (clock.phase() == pf::msg::PHASE_END) {
    spdlog::info("lockstep run ended at step {}: {} poses published", clock.step(), sink_->published());
    dispatch_.finish();
    return;
  }
  if (clock.phase() != pf::msg::PHASE_SENSE || !service::asked(clock, config_.lockstep_node)) return;
  if (clock.step() == acked_step_) {
    ack(acked_step_, acked_stamp_, sink_->published());  // the plant re-sent: answer again
    return;
  }
  pending_sense_ = clock.step();
  pending_stamp_ = clock.stamp_ns();
  answer_pending_sense();
}

void SimBackend::answer_pending_sense() {
  // A sensing phase is answered once this step's truth sample is in, whichever came first.
  if (pending_sense_ == kNoStep || last_truth_step_ != pending_sense_) return;
  acked_step_ = pending_sense_;
  acked_stamp_ = pending_stamp_;
  ack(acked_step_, acked_stamp_, sink_->published());
  pending_sense_ = kNoStep;
}

int SimBackend::run(PoseSink& sink) {
  dispatch_.run([&] {
    sink_ = &sink;
    for (const auto& e : early_) {
      if (const auto* truth = std::get_if<pf::msg::SimTruth>(&e))
        on_truth_sample(*truth);
      else
        on_clock(std::get<pf::msg::LockstepClock>(e));
    }
    early_.clear();
  });
  // Every sample is handled on the DDS thread that delivered it; this one waits for the END.
  dispatch_.wait_until_finished([] { return dds::StopSignal::requested(); });
  dispatch_.close();  // the sink goes after this returns
  return 0;
}

}  // namespace pf::mocap
