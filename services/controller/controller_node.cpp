#include "controller/controller_node.hpp"

#include <spdlog/spdlog.h>

#include "support/msg_convert.hpp"

namespace pf::controller {

ControllerNode::ControllerNode(dds::Participant& participant, uint32_t vehicle, const control::ControllerProfile& profile,
                               service::ClockMode clock)
    : vehicle_(vehicle), clock_(clock), core_(profile) {
  command_writer_ = participant.make_writer<pf::msg::ActuatorCommandPubSubType>(dds::kCommand);
  status_writer_ = participant.make_writer<pf::msg::ControllerStatusPubSubType>(dds::kControllerStatus);
  auto mine = [this](auto&& msg) { return msg.vehicle_id() == vehicle_; };
  pose_reader_ = participant.make_reader<pf::msg::MocapPosePubSubType>(dds::kMocapPose, [this, mine](const auto& m) {
    if (mine(m)) events_.push(m);
  });
  imu_reader_ = participant.make_reader<pf::msg::ImuStatePubSubType>(dds::kImu, [this, mine](const auto& m) {
    if (mine(m)) events_.push(m);
  });
  setpoint_reader_ = participant.make_reader<pf::msg::SetpointPubSubType>(dds::kSetpoint, [this, mine](const auto& m) {
    if (mine(m)) events_.push(m);
  });
  if (clock_ == service::ClockMode::Lockstep) {
    clock_reader_ = participant.make_reader<pf::msg::LockstepClockPubSubType>(
        dds::kLockstepClock, [this, mine](const auto& m) {
          if (mine(m)) events_.push(m);
        });
  }
}

void ControllerNode::handle_setpoint(const pf::msg::Setpoint& s) {
  control::Reference r;
  r.position = service::to_eigen(s.position());
  r.velocity = service::to_eigen(s.velocity());
  r.yaw = s.yaw();
  if (!core_.accept_setpoint(r)) {
    // Rate-limited: a flood of bad set-points must not flood the log either.
    const uint64_t n = core_.setpoints_rejected();
    if (n <= 5 || n % 100 == 0) {
      spdlog::warn("dropped invalid set-point seq {} (NaN/inf or out of range); {} dropped so far; keeping ({}, {}, {})",
                   s.seq(), n, core_.reference().position.x(), core_.reference().position.y(), core_.reference().position.z());
    }
  }
}

void ControllerNode::handle_pose(const pf::msg::MocapPose& p) {
  if (!core_.on_pose(service::to_eigen(p.position()), service::to_eigen(p.velocity()), p.tracking_valid(), p.stamp_ns())) return;
  const auto& out = core_.position_output();
  pf::msg::ControllerStatus st;
  st.vehicle_id(vehicle_);
  st.stamp_ns(p.stamp_ns());
  st.mode(static_cast<uint8_t>(core_.mode()));
  st.force_world(service::to_array(out.force_world));
  st.q_desired(service::to_array(out.q_desired));
  st.omega_desired(service::to_array(out.omega_desired));
  st.thrust(out.thrust);
  st.position_error(service::to_array(out.position_error));
  st.velocity_error(service::to_array(out.velocity_error));
  st.setpoints_rejected(core_.setpoints_rejected());
  status_writer_.write(st);
}

void ControllerNode::handle_imu(const pf::msg::ImuState& imu) {
  const auto out = core_.on_attitude(service::to_eigen(imu.orientation()), service::to_eigen(imu.omega_body()));
  // In real time an idle controller stays silent: the first command arms the vehicle.
  if (clock_ == service::ClockMode::Realtime && core_.mode() == Mode::Idle) return;
  pf::msg::ActuatorCommand c;
  c.vehicle_id(vehicle_);
  c.stamp_ns(imu.stamp_ns());
  c.state_stamp_ns(imu.stamp_ns());
  c.seq(commands_sent_++);
  c.thrust(out.thrust);
  c.torque_body(service::to_array(out.torque_body));
  command_writer_.write(c);
  last_command_ = c;
}

bool ControllerNode::try_answer_control() {
  const auto& clock = *pending_control_;
  // Inputs of this step: the IMU sample stamped now, and exactly as many poses and set-points as
  // the sensors reported having published.
  if (poses_received_ < clock.mocap_count() || setpoints_received_ < clock.setpoint_count()) return false;
  while (!pending_imu_.empty() && pending_imu_.front().stamp_ns() < clock.stamp_ns()) pending_imu_.pop_front();
  if (pending_imu_.empty() || pending_imu_.front().stamp_ns() != clock.stamp_ns()) return false;
  for (const auto& s : pending_setpoints_) handle_setpoint(s);
  pending_setpoints_.clear();
  for (const auto& p : pending_poses_) handle_pose(p);
  pending_poses_.clear();
  handle_imu(pending_imu_.front());
  pending_imu_.pop_front();
  pending_control_.reset();
  return true;
}

int ControllerNode::run() {
  const bool lockstep = clock_ == service::ClockMode::Lockstep;
  while (!dds::StopSignal::requested()) {
    auto event = events_.pop(std::chrono::milliseconds(200));
    if (!event) continue;
    if (auto* s = std::get_if<pf::msg::Setpoint>(&*event)) {
      ++setpoints_received_;
      if (lockstep) pending_setpoints_.push_back(*s);
      else handle_setpoint(*s);
    } else if (auto* p = std::get_if<pf::msg::MocapPose>(&*event)) {
      ++poses_received_;
      if (lockstep) pending_poses_.push_back(*p);
      else handle_pose(*p);
    } else if (auto* imu = std::get_if<pf::msg::ImuState>(&*event)) {
      if (lockstep) pending_imu_.push_back(*imu);
      else handle_imu(*imu);
    } else {
      const auto& clock = std::get<pf::msg::LockstepClock>(*event);
      if (clock.phase() == pf::msg::PHASE_END) {
        spdlog::info("lockstep run ended at step {}: {} commands, {} set-points rejected", clock.step(), commands_sent_,
                     core_.setpoints_rejected());
        return 0;
      }
      if (clock.phase() != pf::msg::PHASE_CONTROL) continue;
      if (last_command_ && last_command_->state_stamp_ns() == clock.stamp_ns()) {
        command_writer_.write(*last_command_);  // the plant re-sent the phase: answer again
        continue;
      }
      pending_control_ = clock;
    }
    if (lockstep && pending_control_) try_answer_control();
  }
  return 0;
}

}  // namespace pf::controller
