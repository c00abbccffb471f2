#include "controller/controller_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <utility>

#include "support/lockstep_ack.hpp"
#include "support/msg_convert.hpp"

namespace pf::controller {
namespace {
// Realtime: how often the watchdog looks at the ages when no sample arrives.
constexpr auto kCheckPeriod = std::chrono::milliseconds(1);
// A turn of the loop this much later than the last one: this process itself did not run (SIGSTOP,
// a long deschedule). What its inputs sent meanwhile is still on its way in from the DDS threads,
// so the watchdog waits this long for it before judging ages: otherwise a controller continued
// after a stop would declare its IMU lost at once, from its own stall (seen in pf-bench-faults).
constexpr auto kOwnStall = std::chrono::milliseconds(20);
constexpr auto kDrainAfterOwnStall = std::chrono::milliseconds(10);
// A status sample every this many IMU steps while no pose drives the position loop (failsafe, a
// late pose): best effort, so one lost sample does not hide the state.
constexpr uint64_t kFailsafeStatusEvery = 10;
const char* mode_name(Mode m) {
  switch (m) {
    case Mode::Idle:
      return "IDLE";
    case Mode::Flying:
      return "FLYING";
    case Mode::Failsafe:
      return "FAILSAFE";
  }
  return "?";
}
}  // namespace

FailsafeConfig with_clock_defaults(FailsafeConfig f, bool lockstep) {
  // Lockstep ages are simulated time: 2.5 periods (the core's default) never fire falsely. On a
  // real scheduler a loaded machine stalls a process for tens of milliseconds (measured here:
  // plant steps 22 ms late), and a false IMU loss cuts the thrust, so realtime keeps a margin.
  if (!lockstep) {
    if (f.pose_timeout_s == 0) f.pose_timeout_s = kRealtimePoseTimeoutS;
    if (f.imu_timeout_s == 0) f.imu_timeout_s = kRealtimeImuTimeoutS;
  }
  return f;
}

ControllerNode::ControllerNode(dds::Participant& participant, uint32_t vehicle,
                               const control::ControllerProfile& profile, const ControllerNodeConfig& config,
                               dds::HealthPublisher& health)
    : vehicle_(vehicle),
      config_(config),
      lockstep_(config.clock == service::ClockMode::Lockstep),
      fault_(service::parse_lockstep_fault(config.fault, lockstep_, {"stop"})),
      core_(profile, with_clock_defaults(config.failsafe, lockstep_)),
      mux_(config.handover, std::isfinite(core_.failsafe_config().setpoint_timeout_s)
                                ? static_cast<uint64_t>(core_.failsafe_config().setpoint_timeout_s * 1e9)
                                : UINT64_MAX),
      health_(health) {
  const auto qos = lockstep_ ? dds::QosSet::Lockstep : dds::QosSet::Realtime;
  core_.set_arm_when_ready(lockstep_ && config_.arm_at_start);
  command_writer_ = participant.make_writer<pf::msg::ActuatorCommandPubSubType>(dds::kCommand, qos);
  status_writer_ = participant.make_writer<pf::msg::ControllerStatusPubSubType>(dds::kControllerStatus, qos);
  auto mine = [this](auto&& msg) { return msg.vehicle_id() == vehicle_; };
  auto handle = [this, mine](const auto& m) {
    if (mine(m)) deliver(m);
  };
  pose_reader_ = participant.make_reader<pf::msg::MocapPosePubSubType>(dds::kMocapPose, handle, qos);
  imu_reader_ = participant.make_reader<pf::msg::ImuStatePubSubType>(dds::kImu, handle, qos);
  setpoint_reader_ = participant.make_reader<pf::msg::SetpointPubSubType>(dds::kSetpoint, handle, qos);
  control_reader_ = participant.make_reader<pf::msg::VehicleControlPubSubType>(dds::kVehicleControl, handle);
  if (lockstep_) {
    ack_writer_ = participant.make_writer<pf::msg::LockstepAckPubSubType>(dds::kLockstepAck);
    clock_reader_ = participant.make_reader<pf::msg::LockstepClockPubSubType>(dds::kLockstepClock, handle);
    // Its own acks come back on this reader too (on the writing thread): dropped before the lock.
    sensor_ack_reader_ = participant.make_reader<pf::msg::LockstepAckPubSubType>(
        dds::kLockstepAck, [this, mine](const pf::msg::LockstepAck& a) {
          if (mine(a) && std::strcmp(a.node().c_str(), service::kControllerPeer) != 0) deliver(a);
        });
  }
  const auto& f = core_.failsafe_config();
  spdlog::info(
      "watchdog: pose {:.4f} s (late after {:.4f} s), IMU {:.4f} s, set-point {:.1f} s; failsafe descent "
      "{:.2f} m/s",
      f.pose_timeout_s, f.pose_late_s, f.imu_timeout_s, f.setpoint_timeout_s, f.descent_speed_mps);
}

void ControllerNode::on_mode_change(uint64_t now_ns) {
  const Mode mode = core_.mode();
  const std::string& reason = core_.mode_reason();
  const bool late = core_.pose_late();
  if (mode == last_mode_ && reason == last_reason_) {
    if (late == last_pose_late_) return;
    // Published at once (that is the detection); logged at debug only: a loaded host makes it flap.
    last_pose_late_ = late;
    publish_status(lockstep_ ? now_ns : last_imu_stamp_ns_, now_ns);
    spdlog::debug("pose {}", late ? "late" : "on time again");
    return;
  }
  last_pose_late_ = late;
  // Recorded at the moment it happens (simulated time in lockstep, the vehicle's IMU clock in
  // realtime), so a fault's detection time can be read off the recording.
  publish_status(lockstep_ ? now_ns : last_imu_stamp_ns_, now_ns);
  // Once per change: a flapping input must not flood the log.
  if (mode == Mode::Failsafe) {
    spdlog::warn("mode {}: {}", mode_name(mode), reason);
  } else {
    spdlog::info("mode {}{}{}", mode_name(mode), reason.empty() ? "" : ": ", reason);
  }
  last_mode_ = mode;
  last_reason_ = reason;
  health_.set(mode == Mode::Failsafe ? pf::msg::HEALTH_DEGRADED : pf::msg::HEALTH_READY,
              std::string("mode ") + mode_name(mode) + (reason.empty() ? "" : ": " + reason));
}

void ControllerNode::check(uint64_t now_ns) {
  if (core_.check(now_ns)) on_mode_change(now_ns);
}

void ControllerNode::handle_setpoint(const pf::msg::Setpoint& s, uint64_t now_ns) {
  control::Reference r;
  r.position = service::to_eigen(s.position());
  r.velocity = service::to_eigen(s.velocity());
  r.yaw = s.yaw();
  if (!core_.admit_setpoint(r)) {
    // Rate-limited: a flood of bad set-points must not flood the log either.
    const uint64_t n = core_.setpoints_rejected();
    if (n <= 5 || n % 100 == 0) {
      spdlog::warn(
          "dropped invalid set-point seq {} from '{}' (NaN/inf or out of range); {} dropped so far; keeping "
          "({}, "
          "{}, {})",
          s.seq(), s.source().to_string(), n, core_.reference().position.x(), core_.reference().position.y(),
          core_.reference().position.z());
    }
  } else {
    // Into a kept buffer: to_string() would allocate per set-point for a long source name.
    setpoint_source_.assign(s.source().c_str(), s.source().size());
    mux_.offer(setpoint_source_, s.priority(), s.released(), r, now_ns);
  }
  apply_setpoint_mux(now_ns);
  on_mode_change(now_ns);
}

void ControllerNode::apply_setpoint_mux(uint64_t now_ns) {
  const auto reference = mux_.update(now_ns);
  if (!reference || mux_.version() == mux_applied_version_) return;
  mux_applied_version_ = mux_.version();
  core_.accept_setpoint(*reference, mux_.owner_received_ns());
  if (!mux_owner_logged_ || mux_.owner() != *mux_owner_logged_) {
    if (!mux_owner_logged_) {
      spdlog::info("set-points from '{}'", mux_.owner());
    } else {
      spdlog::info("set-points from '{}' (was '{}'): hand-over slew from ({:.2f}, {:.2f}, {:.2f})",
                   mux_.owner(), *mux_owner_logged_, reference->position.x(), reference->position.y(),
                   reference->position.z());
    }
    mux_owner_logged_ = mux_.owner();
  }
}

void ControllerNode::publish_status(uint64_t stamp_ns, uint64_t now_ns) {
  const auto& out = core_.position_output();
  pf::msg::ControllerStatus st;
  st.vehicle_id(vehicle_);
  st.stamp_ns(stamp_ns);
  st.mode(static_cast<uint8_t>(core_.mode()));
  st.force_world(service::to_array(out.force_world));
  st.q_desired(service::to_array(out.q_desired));
  st.omega_desired(service::to_array(out.omega_desired));
  st.thrust(out.thrust);
  st.position_error(service::to_array(out.position_error));
  st.velocity_error(service::to_array(out.velocity_error));
  st.attitude_error(service::to_array(core_.last_attitude_output().attitude_error));
  st.setpoints_rejected(core_.setpoints_rejected());
  st.inputs_fresh(core_.inputs_fresh(now_ns));
  st.pose_late(core_.pose_late());
  // fixed_string cuts to the IDL bound in place (a substr would allocate per status).
  st.mode_reason(core_.mode_reason());
  st.setpoint_source(mux_.owner());
  const auto& reference = core_.reference();
  st.reference_position(service::to_array(reference.position));
  st.reference_velocity(service::to_array(reference.velocity));
  st.reference_yaw(reference.yaw);
  status_writer_.write(st);
}

void ControllerNode::handle_pose(const pf::msg::MocapPose& p, uint64_t now_ns) {
  // Each position-loop step moves a hand-over slew on and notices an owner gone stale.
  apply_setpoint_mux(now_ns);
  const bool ran = core_.on_pose(service::to_eigen(p.position()), service::to_eigen(p.orientation()),
                                 service::to_eigen(p.velocity()), p.tracking_valid(), p.stamp_ns(), now_ns);
  on_mode_change(now_ns);
  if (!ran) return;
  // Lockstep: published after this step's attitude loop, so the status's attitude_error belongs
  // to its q_desired (2 ln(q (x) q_d*) of this very step).
  if (lockstep_) {
    status_due_stamp_ = p.stamp_ns();
  } else {
    // The vehicle's clock, like every other realtime status: a NatNet or VRPN pose carries the
    // mocap host's time, and statuses on two clocks cannot be ordered (an IAE over the recording
    // jumped by 10^9 s where a pose-late status came between two pose-driven ones).
    publish_status(last_imu_stamp_ns_, now_ns);
  }
}

bool ControllerNode::handle_imu(const pf::msg::ImuState& imu, uint64_t now_ns) {
  last_imu_stamp_ns_ = imu.stamp_ns();
  const auto out =
      core_.on_attitude(service::to_eigen(imu.orientation()), service::to_eigen(imu.omega_body()), now_ns,
                        service::to_eigen(imu.accel_body()));
  on_mode_change(now_ns);
  ++imu_steps_;
  if ((core_.mode() == Mode::Failsafe || core_.pose_late()) && imu_steps_ % kFailsafeStatusEvery == 0)
    publish_status(imu.stamp_ns(), now_ns);
  if (!out || core_.imu_lost()) return false;
  // Not armed: nothing to fly, but the stream stays fresh and says whether the inputs are, for
  // the vehicle's arming check. A vehicle armed while this controller missed the ARM gets no
  // thrust from it.
  control::AttitudeLoopOutput command = core_.mode() == Mode::Idle ? control::AttitudeLoopOutput{} : *out;
  if (fault_.active(imu.stamp_ns())) {
    if (!fault_logged_)
      spdlog::warn("fault injected: commands stopped at t = {:.3f} s", imu.stamp_ns() * 1e-9);
    fault_logged_ = true;
    return false;
  }
  pf::msg::ActuatorCommand c;
  c.vehicle_id(vehicle_);
  c.stamp_ns(imu.stamp_ns());
  c.state_stamp_ns(imu.stamp_ns());
  c.seq(commands_sent_++);
  c.thrust(command.thrust);
  c.torque_body(service::to_array(command.torque_body));
  c.controller_mode(static_cast<uint8_t>(core_.mode()));
  c.inputs_fresh(core_.inputs_fresh(now_ns));
  command_writer_.write(c);
  last_command_ = c;
  return true;
}

void ControllerNode::handle_control(const pf::msg::VehicleControl& c, uint64_t now_ns) {
  const std::string sender = c.sender().to_string();
  if (c.action() == pf::msg::CONTROL_ARM) {
    std::string why;
    if (core_.arm(now_ns, &why)) {
      spdlog::info("ARM from '{}': flying", sender);
    } else {
      spdlog::warn("ARM from '{}' refused: {}", sender, why);
    }
  } else if (c.action() == pf::msg::CONTROL_DISARM || c.action() == pf::msg::CONTROL_KILL) {
    core_.disarm();
    spdlog::info("{} from '{}': idle", c.action() == pf::msg::CONTROL_KILL ? "KILL" : "DISARM", sender);
  }
  on_mode_change(now_ns);
}

bool ControllerNode::inputs_held(const std::vector<lockstep::SensorCount>& sensors, uint64_t imu_due) const {
  return poses_received_ >= lockstep::due_on(sensors, dds::kMocapPose) &&
         setpoints_received_ >= lockstep::due_on(sensors, dds::kSetpoint) && imu_received_ >= imu_due;
}

bool ControllerNode::try_answer_control() {
  const auto& clock = *pending_control_;
  // Inputs of this step: exactly as many poses, set-points and IMU samples as the sensors and
  // the plant reported having published, summed over every sensor of a topic; at a sensing step
  // the asked sensors' acks of it say so.
  std::vector<lockstep::SensorCount> counts = service::sensor_counts(clock);
  if (clock.phase() == pf::msg::PHASE_SENSE) {
    for (const auto& name : clock.asked()) {
      const std::string sensor = name.to_string();
      if (!sensor_acks_.answered(sensor, clock.step())) return false;
      for (auto& c : counts) {
        if (c.name == sensor) c = sensor_acks_.count(sensor);
      }
    }
  }
  const uint64_t step = clock.step(), now = clock.stamp_ns();
  sensor_acks_.enter_step(step, now);
  if (lockstep_sensors_) {
    // A volunteer is not asked: its ack of this step, where its lookahead names it, counts.
    auto volunteered = with_volunteers(std::move(counts), step, now, clock.imu_count());
    if (!volunteered) return false;
    counts = std::move(*volunteered);
  }
  if (!inputs_held(counts, clock.imu_count())) return false;
  pending_control_.reset();
  answer_step(step, now);
  return true;
}

bool ControllerNode::try_answer_quiet() {
  // A step without a clock: the plant's lookahead found no sensor to ask at it (a volunteer acks
  // unasked). The sensors' acks are here too, so the same judgement can be made here; where this
  // copy of them is behind, it errs towards "a sensor may publish" and waits for the clock or the
  // next ack.
  if (!lockstep_sensors_ || pending_imu_.empty()) return false;
  while (!pending_imu_.empty() && last_answered_step_ && pending_imu_.front().seq() <= *last_answered_step_)
    pending_imu_.pop_front();
  if (pending_imu_.empty()) return false;
  const pf::msg::ImuState& imu = pending_imu_.front();
  const uint64_t step = imu.seq(), stamp = imu.stamp_ns();
  sensor_acks_.enter_step(step, stamp);
  for (const auto& sensor : *lockstep_sensors_) {
    // An ack of this very step can overtake the IMU sample: then the step is a sensing step and
    // its clock is on the way. The judgement below is about the acks of earlier steps only.
    // Not a volunteer's: it acks unasked, and no clock follows.
    if (!sensor_acks_.volunteers(sensor) && sensor_acks_.answered(sensor, step)) return false;
  }
  if (!sensor_acks_.to_ask(*lockstep_sensors_, stamp).empty()) return false;
  const auto counts = with_volunteers(sensor_acks_.counts(*lockstep_sensors_), step, stamp, 0);
  if (!counts || !inputs_held(*counts, 0)) return false;
  answer_step(step, stamp);
  return true;
}

std::optional<std::vector<lockstep::SensorCount>> ControllerNode::with_volunteers(
    std::vector<lockstep::SensorCount> counts, uint64_t step, uint64_t stamp_ns, uint64_t imu_due) {
  if (!sensor_acks_.any_volunteer_awaited(*lockstep_sensors_, step, stamp_ns))
    return sensor_acks_.with_volunteers(std::move(counts), *lockstep_sensors_, step, stamp_ns);
  // A mocap sends its pose before its ack, and a frame is one pose: the pose of the first step
  // it may publish at says what the ack will. Answering on it takes the ack's delivery off the
  // step's critical path; a dropped frame sends no pose, and then the ack decides.
  if (last_answered_step_ != step - 1) return std::nullopt;
  auto bound = sensor_acks_.with_volunteers_publishing(std::move(counts), *lockstep_sensors_, step, stamp_ns,
                                                       last_answered_stamp_, dds::kMocapPose);
  if (!bound || !inputs_held(*bound, imu_due)) return std::nullopt;
  ++answered_before_ack_;
  return bound;
}

void ControllerNode::answer_step(uint64_t step, uint64_t now) {
  // Several sources of one topic (two mocap systems, a mission and a joystick replay) arrive in
  // an order DDS does not fix; the step's inputs are handled in one that depends on their content
  // only. Stable: one source's samples of one stamp keep the order it published them in.
  std::stable_sort(pending_setpoints_.begin(), pending_setpoints_.end(), [](const auto& a, const auto& b) {
    return std::make_tuple(a.stamp_ns(), a.source().to_string(), a.priority()) <
           std::make_tuple(b.stamp_ns(), b.source().to_string(), b.priority());
  });
  // A mocap system sends one pose per frame time, so poses of one stamp come from different
  // systems and their whole content orders them.
  std::stable_sort(pending_poses_.begin(), pending_poses_.end(), [](const auto& a, const auto& b) {
    return std::make_tuple(a.stamp_ns(), a.frame_number(), a.tracking_valid(), a.position(), a.orientation(),
                           a.velocity()) < std::make_tuple(b.stamp_ns(), b.frame_number(), b.tracking_valid(),
                                                           b.position(), b.orientation(), b.velocity());
  });
  for (const auto& s : pending_setpoints_) handle_setpoint(s, now);
  pending_setpoints_.clear();
  for (const auto& p : pending_poses_) handle_pose(p, now);
  pending_poses_.clear();
  while (!pending_imu_.empty() && pending_imu_.front().stamp_ns() < now) pending_imu_.pop_front();
  bool sent = false;
  if (!pending_imu_.empty() && pending_imu_.front().stamp_ns() == now) {
    sent = handle_imu(pending_imu_.front(), now);
    pending_imu_.pop_front();
  } else {
    check(now);  // no IMU sample this step: the watchdog still runs on simulated time
  }
  if (status_due_stamp_) {
    publish_status(*status_due_stamp_, now);
    status_due_stamp_.reset();
  }
  if (!sent) queue_ack(step);
  last_answered_step_ = step;
  last_answered_stamp_ = now;
}

void ControllerNode::queue_ack(uint64_t step) {
  if (acks_out_count_ == acks_out_.size()) {
    // Never more than two per sample (a repeated phase, then the next step); kept bounded.
    acks_out_[acks_out_count_ - 1] = {step, commands_sent_};
    return;
  }
  acks_out_[acks_out_count_++] = {step, commands_sent_};
}

template <class Msg>
void ControllerNode::deliver(const Msg& m) {
  std::array<OutgoingAck, 4> acks{};
  std::size_t ack_count = 0;
  dispatch_.run([&] {
    on_sample(m, lockstep_ ? 0 : service::monotonic_ns());
    if (lockstep_) {
      if (pending_control_)
        try_answer_control();
      else
        try_answer_quiet();
    }
    acks = acks_out_;
    ack_count = std::exchange(acks_out_count_, 0);
  });
  for (std::size_t i = 0; i < ack_count; ++i)
    service::send_ack(ack_writer_, vehicle_, service::kControllerPeer, acks[i].step, acks[i].commands_sent);
}

void ControllerNode::on_sample(const pf::msg::Setpoint& s, uint64_t now_ns) {
  ++setpoints_received_;
  if (lockstep_)
    pending_setpoints_.push_back(s);
  else
    handle_setpoint(s, now_ns);
}

void ControllerNode::on_sample(const pf::msg::MocapPose& p, uint64_t now_ns) {
  ++poses_received_;
  if (lockstep_)
    pending_poses_.push_back(p);
  else
    handle_pose(p, now_ns);
}

void ControllerNode::on_sample(const pf::msg::ImuState& imu, uint64_t now_ns) {
  ++imu_received_;
  if (lockstep_)
    pending_imu_.push_back(imu);
  else
    handle_imu(imu, now_ns);
}

void ControllerNode::on_sample(const pf::msg::VehicleControl& c, uint64_t now_ns) {
  // Lockstep: simulated time of the last step answered; an operator's ARM is not part of the
  // deterministic schedule anyway.
  handle_control(c, lockstep_ ? (last_command_ ? last_command_->stamp_ns() : 0) : now_ns);
}

void ControllerNode::on_sample(const pf::msg::LockstepAck& a, uint64_t) {
  sensor_acks_.record(a.node().to_string(), service::ledger_answer(a));
}

void ControllerNode::on_sample(const pf::msg::LockstepClock& clock, uint64_t) {
  if (clock.phase() == pf::msg::PHASE_END) {
    spdlog::info(
        "lockstep run ended at step {}: {} commands, {} set-points rejected; {} steps answered on a "
        "volunteer's sample before its ack",
        clock.step(), commands_sent_, core_.setpoints_rejected(), answered_before_ack_);
    dispatch_.finish();
    return;
  }
  if (!clock.lookahead()) {
    lockstep_sensors_.reset();  // every step has a clock: answer clocks only
  } else if (!lockstep_sensors_) {
    lockstep_sensors_.emplace();  // the same list all run long
    for (const auto& name : clock.sensors()) lockstep_sensors_->push_back(name.to_string());
  }
  // A progress sample is answered by nobody, but it may be what makes a waiting IMU answerable.
  const bool answerable = clock.phase() == pf::msg::PHASE_CONTROL || clock.phase() == pf::msg::PHASE_SENSE;
  if (!answerable || (last_answered_step_ && clock.step() < *last_answered_step_)) {
    // nothing to answer; an old clock repeated
  } else if (last_answered_step_ == clock.step()) {
    // The plant re-sent the phase: answer again, the same way.
    if (last_command_ && last_command_->state_stamp_ns() == clock.stamp_ns()) {
      command_writer_.write(*last_command_);
    } else {
      queue_ack(clock.step());
    }
  } else {
    pending_control_ = clock;
  }
}

int ControllerNode::run() {
  if (!lockstep_) return run_realtime_watchdog();
  // Every sample is handled where it arrives; this thread only waits for the END.
  dispatch_.wait_until_finished([] { return dds::StopSignal::requested(); });
  return 0;
}

int ControllerNode::run_realtime_watchdog() {
  auto next_check = std::chrono::steady_clock::now();
  auto last_turn = next_check;
  while (!dds::StopSignal::requested()) {
    dispatch_.wait_finished(kCheckPeriod);
    const auto turn = std::chrono::steady_clock::now();
    // A turn this late means this process did not run: the samples its inputs sent meanwhile
    // are still coming in on the DDS threads and must refresh the ages before they are judged.
    if (turn - last_turn > kOwnStall) next_check = std::max(next_check, turn + kDrainAfterOwnStall);
    last_turn = turn;
    if (turn < next_check) continue;
    dispatch_.run([&] { check(service::monotonic_ns()); });
    next_check = std::chrono::steady_clock::now() + kCheckPeriod;
  }
  return 0;
}

}  // namespace pf::controller
