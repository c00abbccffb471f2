#include "joystick/joystick_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "support/msg_convert.hpp"

namespace pf::joystick {
namespace {
double yaw_of(const std::array<double, 4>& q) {  // (w, x, y, z), body -> world
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}
}  // namespace

JoystickNode::JoystickNode(dds::Participant& participant, uint32_t vehicle, InputDevice& device,
                           JoystickPilot& pilot, const JoystickServiceConfig& config,
                           dds::HealthPublisher& health)
    : vehicle_(vehicle),
      device_(device),
      pilot_(pilot),
      config_(config),
      health_(health),
      owner_logged_(pilot.owner()) {
  setpoint_writer_ =
      participant.make_writer<pf::msg::SetpointPubSubType>(dds::kSetpoint, dds::QosSet::Realtime);
  raw_writer_ =
      participant.make_writer<pf::msg::JoystickRawPubSubType>(dds::kJoystickRaw, dds::QosSet::Realtime);
  control_writer_ = participant.make_writer<pf::msg::VehicleControlPubSubType>(dds::kVehicleControl);
  pose_reader_ = participant.make_reader<pf::msg::MocapPosePubSubType>(
      dds::kMocapPose,
      [this](const pf::msg::MocapPose& p) {
        if (p.vehicle_id() != vehicle_ || !p.tracking_valid()) return;
        std::lock_guard lock(inputs_mutex_);
        pose_ = p;
      },
      dds::QosSet::Realtime);
  status_reader_ = participant.make_reader<pf::msg::ControllerStatusPubSubType>(
      dds::kControllerStatus,
      [this](const pf::msg::ControllerStatus& s) {
        if (s.vehicle_id() != vehicle_) return;
        std::lock_guard lock(inputs_mutex_);
        status_ = s;
      },
      dds::QosSet::Realtime);
}

void JoystickNode::send(Action action) {
  pf::msg::VehicleControl c;
  c.vehicle_id(vehicle_);
  c.stamp_ns(service::wall_clock_ns());
  c.seq(++controls_sent_);
  c.action(static_cast<uint8_t>(action));  // ControlAction values are CONTROL_*
  c.sender("pf-joystick");
  const bool ok = control_writer_.write(c);
  if (ok) {
    spdlog::info("{} sent", vehicle::to_string(action));
  } else {
    spdlog::error("{} could not be sent (DDS refused the sample)", vehicle::to_string(action));
  }
}

void JoystickNode::publish_raw() {
  const auto& s = pilot_.state();
  pf::msg::JoystickRaw m;
  m.vehicle_id(vehicle_);
  m.stamp_ns(service::wall_clock_ns());
  m.device(device_.name().substr(0, 128));
  m.axes(std::vector<int16_t>(s.axes.begin(), s.axes.end()));
  m.buttons(std::vector<bool>(s.buttons.begin(), s.buttons.end()));
  m.connected(pilot_.connected());
  raw_writer_.write(m);
}

void JoystickNode::try_open(uint64_t now_ns) {
  if (device_.is_open() || now_ns < next_open_ns_) return;
  next_open_ns_ = now_ns + static_cast<uint64_t>(config_.reconnect_period_s * 1e9);
  std::string why;
  if (device_.open(&why)) {
    open_error_logged_.clear();
    return;
  }
  // Once per distinct reason: a pad that stays unplugged must not flood the log.
  if (why != open_error_logged_) {
    spdlog::warn("no gamepad: {}; retrying every {:.1f} s{}", why, config_.reconnect_period_s,
                 pilot_.owner() == Owner::Joystick ? "; holding the set-point" : "");
    health_.set(pf::msg::HEALTH_DEGRADED, "no gamepad: " + why);
    open_error_logged_ = why;
  }
}

void JoystickNode::lose_device(const std::string& why) {
  device_.close();
  next_open_ns_ = 0;  // look for it again at once: a replug is often quick
  if (!pilot_.connected()) return;
  pilot_.on_lost();
  spdlog::warn("gamepad lost ({}): {}", why,
               pilot_.owner() == Owner::Joystick
                   ? "holding position, sticks ignored until it is back and centred"
                   : "the mission keeps command");
  health_.set(pf::msg::HEALTH_DEGRADED, "gamepad lost (" + why + "): holding position");
  publish_raw();
}

void JoystickNode::read_device(std::chrono::milliseconds timeout, uint64_t now_ns) {
  events_.clear();
  const ReadResult r = device_.read(events_, timeout);
  if (r == ReadResult::Lost) {
    lose_device("device closed");
    return;
  }
  if (r == ReadResult::Timeout) {
    if (pilot_.connected() && config_.silence_timeout_s > 0 &&
        now_ns - last_event_ns_ > static_cast<uint64_t>(config_.silence_timeout_s * 1e9)) {
      lose_device("silent for more than " + std::to_string(config_.silence_timeout_s) + " s");
    }
    return;
  }
  last_event_ns_ = service::monotonic_ns();
  if (!pilot_.connected()) {
    pilot_.on_connected();
    spdlog::info("gamepad {}: {}; sticks ignored until centred", ever_connected_ ? "back" : "connected",
                 device_.name());
    health_.set(pf::msg::HEALTH_READY, "gamepad " + device_.name() + " (" + pilot_.mapping().name + ")");
    ever_connected_ = true;
  }
  for (const auto& e : events_) pilot_.on_event(e);
  for (Action a : pilot_.take_actions()) send(a);
  publish_raw();
}

void JoystickNode::tick(double dt) {
  {
    std::lock_guard lock(inputs_mutex_);
    if (pose_) pilot_.set_vehicle_pose(service::to_eigen(pose_->position()), yaw_of(pose_->orientation()));
    if (status_ && !status_->setpoint_source().to_string().empty()) {
      control::Reference r;
      r.position = service::to_eigen(status_->reference_position());
      r.velocity = service::to_eigen(status_->reference_velocity());
      r.yaw = status_->reference_yaw();
      pilot_.set_reference_in_force(r);
    }
  }
  const PilotStep step = pilot_.step(dt);
  for (Action a : pilot_.take_actions()) send(a);
  for (const auto& n : pilot_.take_notices()) spdlog::info("{}", n);
  if (pilot_.owner() != owner_logged_) {
    owner_logged_ = pilot_.owner();
    health_.set(pilot_.connected() ? pf::msg::HEALTH_READY : pf::msg::HEALTH_DEGRADED,
                std::string("command: ") + to_string(owner_logged_));
  }
  if (!step.setpoint) return;
  pf::msg::Setpoint m;
  m.vehicle_id(vehicle_);
  m.source("joystick");
  m.stamp_ns(service::wall_clock_ns());
  m.seq(setpoints_sent_);
  m.position(service::to_array(step.setpoint->position));
  m.velocity(service::to_array(step.setpoint->velocity));
  m.yaw(step.setpoint->yaw);
  m.priority(static_cast<uint8_t>(config_.priority));
  m.released(!step.claim);
  if (setpoint_writer_.write(m)) ++setpoints_sent_;
}

int JoystickNode::run() {
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / config_.rate_hz));
  auto next_tick = std::chrono::steady_clock::now();
  auto last_tick = next_tick;
  while (!dds::StopSignal::requested()) {
    const uint64_t now_ns = service::monotonic_ns();
    try_open(now_ns);
    const auto now = std::chrono::steady_clock::now();
    const auto wait =
        std::chrono::duration_cast<std::chrono::milliseconds>(std::max(next_tick - now, now - now));
    if (device_.is_open()) {
      read_device(std::min(wait, std::chrono::milliseconds(20)), now_ns);
    } else if (dds::StopSignal::wait_for(
                   std::min<std::chrono::steady_clock::duration>(wait, std::chrono::milliseconds(20)))) {
      break;
    }
    const auto after = std::chrono::steady_clock::now();
    if (after < next_tick) continue;
    tick(std::chrono::duration<double>(after - last_tick).count());
    last_tick = after;
    next_tick += period;
    // Behind by more than a period (the process was descheduled): start again from now, no burst.
    if (after - next_tick > period) next_tick = after + period;
  }
  spdlog::info("stopped: {} set-points, {} arming requests sent", setpoints_sent_, controls_sent_);
  return 0;
}

}  // namespace pf::joystick
