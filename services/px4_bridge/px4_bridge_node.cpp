#include "px4_bridge/px4_bridge_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "config/yaml_config.hpp"
#include "px4/px4_constants.hpp"
#include "px4_bridge/px4_wire.hpp"
#include "support/msg_convert.hpp"
#include "support/vehicle_status_message.hpp"

namespace pf::px4_bridge {

namespace msgs = px4_msgs::msg::dds_;

namespace {

constexpr const char* kReaderProfile = "px4:fmu-out";
constexpr const char* kWriterProfile = "px4:fmu-in";
constexpr uint64_t kMismatchReportPeriodNs = 2'000'000'000ull;

const px4::Release& checked_release(const BridgeConfig& config) {
  const px4::Release& release = px4::find_release(config.release);
  if (release.idl_dir != PF_PX4_BUILT_RELEASE) {
    throw config::ConfigError(
        "release " + release.name + ": this build speaks the px4_msgs layouts of idl/px4/" +
        PF_PX4_BUILT_RELEASE + "; build with -DPF_PX4_RELEASE_DIR=" +
        (release.idl_dir.empty() ? "<a directory written for " + release.name + ">" : release.idl_dir));
  }
  return release;
}

const BridgeConfig& checked_airframe(const BridgeConfig& config) {
  if (const std::string e = px4::airframe_error(config.airframe); !e.empty())
    throw config::ConfigError("airframe: " + e);
  const std::string hover = px4::hover_check(config.airframe, config.mass_kg, config.gravity);
  if (hover.find("cannot hover") != std::string::npos) throw config::ConfigError("airframe: " + hover);
  return config;
}

}  // namespace

Px4BridgeNode::Px4BridgeNode(const BridgeConfig& config, const dds::CommonOptions& common)
    : config_(checked_airframe(config)),
      common_(common),
      release_(checked_release(config)),
      supervisor_(config.offboard),
      vehicle_(
          config.safety, config.airframe, supervisor_,
          [this](const px4::NormalisedSetpoint& s) { publish_setpoint(s); }, [] {}),
      odometry_to_imu_(config.gravity),
      participant_(common.domain, "pf-px4-bridge", dds::participant_profile_for(dds::QosSet::Realtime)),
      health_(participant_, common.vehicle, "pf-px4-bridge") {
  if (const std::string hover = px4::hover_check(config_.airframe, config_.mass_kg, config_.gravity);
      !hover.empty())
    spdlog::warn("airframe: {}", hover);
  spdlog::info("PX4 {} (namespace '{}'): hover throttle {:.3f} with the configured airframe", release_.name,
               config_.ns, px4::hover_throttle(config_.airframe, config_.mass_kg, config_.gravity));

  heartbeat_writer_ = participant_.make_writer_with_profile<msgs::OffboardControlMode_PubSubType>(
      topic_in("offboard_control_mode"), kWriterProfile);
  thrust_writer_ = participant_.make_writer_with_profile<msgs::VehicleThrustSetpoint_PubSubType>(
      topic_in("vehicle_thrust_setpoint"), kWriterProfile);
  torque_writer_ = participant_.make_writer_with_profile<msgs::VehicleTorqueSetpoint_PubSubType>(
      topic_in("vehicle_torque_setpoint"), kWriterProfile);
  command_writer_ = participant_.make_writer_with_profile<msgs::VehicleCommand_PubSubType>(
      topic_in("vehicle_command"), kWriterProfile);
  if (config_.visual_odometry) {
    visual_odometry_writer_ = participant_.make_opaque_writer(
        topic_in("vehicle_visual_odometry"), px4::wire_type("VehicleOdometry"),
        4 * body_bytes("VehicleOdometry") + 64, kWriterProfile);
  }
  // PX4's writers are read as bytes: the size is checked against the release before decoding.
  auto opaque = [this](const std::string& uorb, const std::string& type,
                       void (Px4BridgeNode::*handler)(const dds::OpaqueSample&)) {
    return participant_.make_opaque_reader(
        topic_out(uorb), px4::wire_type(type), 4 * body_bytes(type) + 64, kReaderProfile,
        [this, handler](const dds::OpaqueSample& s) { (this->*handler)(s); });
  };
  status_reader_ = opaque("vehicle_status", "VehicleStatus", &Px4BridgeNode::on_px4_status);
  ack_reader_ = opaque("vehicle_command_ack", "VehicleCommandAck", &Px4BridgeNode::on_px4_ack);
  odometry_reader_ = opaque("vehicle_odometry", "VehicleOdometry", &Px4BridgeNode::on_px4_odometry);

  const auto rt = dds::QosSet::Realtime;
  imu_writer_ = participant_.make_writer<pf::msg::ImuStatePubSubType>(dds::kImu, rt);
  status_writer_ = participant_.make_writer<pf::msg::VehicleStatusPubSubType>(dds::kVehicleStatus, rt);
  command_reader_ = participant_.make_reader<pf::msg::ActuatorCommandPubSubType>(
      dds::kCommand, [this](const pf::msg::ActuatorCommand& c) { on_command(c); }, rt,
      [this] { vehicle_.deadline_missed(service::wall_clock_ns()); });
  control_reader_ = participant_.make_reader<pf::msg::VehicleControlPubSubType>(
      dds::kVehicleControl, [this](const pf::msg::VehicleControl& c) { on_control(c); });
  if (config_.visual_odometry) {
    pose_reader_ = participant_.make_reader<pf::msg::MocapPosePubSubType>(
        dds::kMocapPose, [this](const pf::msg::MocapPose& p) { on_pose(p); }, rt);
  }
}

std::string Px4BridgeNode::topic_in(const std::string& uorb) const {
  return px4::wire_topic(release_, config_.ns, px4::Direction::In, uorb);
}
std::string Px4BridgeNode::topic_out(const std::string& uorb) const {
  return px4::wire_topic(release_, config_.ns, px4::Direction::Out, uorb);
}
uint32_t Px4BridgeNode::body_bytes(const std::string& type) const { return release_.body_bytes.at(type); }

void Px4BridgeNode::on_command(const pf::msg::ActuatorCommand& c) {
  if (c.vehicle_id() != common_.vehicle) return;
  vehicle::Command command;
  command.state_stamp_ns = c.state_stamp_ns();
  command.thrust = c.thrust();
  command.torque_body = service::to_eigen(c.torque_body());
  command.controller_ready = c.inputs_fresh();
  command_state_stamp_ns_.store(c.state_stamp_ns());
  vehicle_.submit(command, service::wall_clock_ns());
}

void Px4BridgeNode::publish_setpoint(const px4::NormalisedSetpoint& s) {
  const uint64_t now_ns = service::wall_clock_ns();
  if (!supervisor_.setpoints_allowed(now_ns)) {
    setpoints_withheld_.fetch_add(1);
    return;
  }
  const uint64_t now_us = now_ns / 1000ull;
  const uint64_t sample_us = command_state_stamp_ns_.load() / 1000ull;
  msgs::VehicleThrustSetpoint_ thrust;
  thrust.timestamp(now_us);
  thrust.timestamp_sample(sample_us);
  thrust.xyz({s.thrust_frd.x(), s.thrust_frd.y(), s.thrust_frd.z()});
  msgs::VehicleTorqueSetpoint_ torque;
  torque.timestamp(now_us);
  torque.timestamp_sample(sample_us);
  torque.xyz({s.torque_frd.x(), s.torque_frd.y(), s.torque_frd.z()});
  const bool ok = thrust_writer_.write(thrust) && torque_writer_.write(torque);
  if (ok) setpoints_published_.fetch_add(1);
}

void Px4BridgeNode::on_control(const pf::msg::VehicleControl& c) {
  if (c.vehicle_id() != common_.vehicle) return;
  if (c.action() > pf::msg::CONTROL_KILL) {
    spdlog::warn("ignored a vehicle control with unknown action {} from '{}'", c.action(),
                 c.sender().to_string());
    return;
  }
  const uint64_t now_ns = service::wall_clock_ns();
  const auto action = static_cast<vehicle::ControlAction>(c.action());
  const auto result = vehicle_.control(action, c.sender().to_string(), now_ns);
  if (!result.accepted) {
    spdlog::warn("{} from '{}' refused: {}", vehicle::to_string(action), c.sender().to_string(),
                 result.reason);
    return;
  }
  switch (action) {
    case vehicle::ControlAction::Arm:
      if (result.reason != "already armed") supervisor_.request_arm(now_ns);
      break;
    case vehicle::ControlAction::Disarm:
      supervisor_.request_disarm(false, now_ns);
      break;
    case vehicle::ControlAction::Kill:
      supervisor_.request_disarm(true, now_ns);
      break;
  }
}

void Px4BridgeNode::on_pose(const pf::msg::MocapPose& p) {
  if (p.vehicle_id() != common_.vehicle || !p.tracking_valid()) return;
  if (!service::all_finite(p.position()) || !service::all_finite(p.orientation())) return;
  // EKF2 wants 30-50 Hz; a faster mocap is decimated by its own stamps.
  const uint64_t min_gap_ns = static_cast<uint64_t>(1e9 / config_.visual_odometry_rate_hz * 0.95);
  const uint64_t last = last_visual_odometry_ns_.load();
  if (last != 0 && p.stamp_ns() >= last && p.stamp_ns() < last + min_gap_ns) return;
  last_visual_odometry_ns_.store(p.stamp_ns());
  const px4::VisualOdometry v =
      px4::pose_to_visual_odometry(p.stamp_ns(), service::to_eigen(p.position()),
                                   service::to_eigen(p.orientation()), service::to_eigen(p.velocity()));
  msgs::VehicleOdometry_ m;
  m.timestamp(service::wall_clock_ns() / 1000ull);
  m.timestamp_sample(v.timestamp_sample_us);
  m.pose_frame(px4::kPoseFrameNed);
  m.position(v.position_ned);
  m.q(v.q);
  m.velocity_frame(px4::kVelocityFrameNed);
  m.velocity(v.velocity_ned);
  m.angular_velocity(v.angular_velocity_frd);
  m.position_variance(v.position_variance);
  m.orientation_variance(v.orientation_variance);
  m.velocity_variance(v.velocity_variance);
  if (visual_odometry_writer_.write(dds::OpaqueSample{px4::encode<msgs::VehicleOdometry_PubSubType>(m)}))
    visual_odometry_sent_.fetch_add(1);
}

void Px4BridgeNode::layout_mismatch(const std::string& topic, const std::string& what) {
  std::lock_guard lock(mismatch_mutex_);
  auto& m = mismatches_[topic];
  if (m.count++ == 0)
    spdlog::error("{}: sample not in the {} layout ({}); ignored, counted", topic, release_.name, what);
  m.last = what;
}

void Px4BridgeNode::report_mismatches(uint64_t now_ns) {
  std::string detail;
  {
    std::lock_guard lock(mismatch_mutex_);
    if (now_ns < last_mismatch_report_ns_ + kMismatchReportPeriodNs) return;
    last_mismatch_report_ns_ = now_ns;
    for (auto& [topic, m] : mismatches_) {
      if (m.count == m.reported) continue;
      spdlog::warn(
          "{}: {} sample(s) not in the {} layout so far (last: {}); is the firmware another release?", topic,
          m.count, release_.name, m.last);
      m.reported = m.count;
      detail += (detail.empty() ? "" : "; ") + topic + ": " + std::to_string(m.count) +
                " samples not in the " + release_.name + " layout (" + m.last + ")";
    }
  }
  if (!detail.empty()) health_.set(pf::msg::HEALTH_DEGRADED, detail);
}

void Px4BridgeNode::on_px4_status(const dds::OpaqueSample& sample) {
  px4::DecodeError error;
  const auto s =
      px4::decode<msgs::VehicleStatus_PubSubType>(sample, body_bytes("VehicleStatus"), release_.name, &error);
  if (!s) return layout_mismatch(topic_out("vehicle_status"), error.what);
  px4::Px4Status status;
  status.arming_state = s->arming_state();
  status.nav_state = s->nav_state();
  status.failsafe = s->failsafe();
  status.preflight_checks_pass = s->pre_flight_checks_pass();
  supervisor_.on_px4_status(status, service::wall_clock_ns());
}

void Px4BridgeNode::on_px4_ack(const dds::OpaqueSample& sample) {
  px4::DecodeError error;
  const auto a = px4::decode<msgs::VehicleCommandAck_PubSubType>(sample, body_bytes("VehicleCommandAck"),
                                                                 release_.name, &error);
  if (!a) return layout_mismatch(topic_out("vehicle_command_ack"), error.what);
  if (a->target_system() != config_.source_system && a->target_system() != 0) return;  // someone else's
  supervisor_.on_ack(a->command(), a->result(), service::wall_clock_ns());
}

void Px4BridgeNode::on_px4_odometry(const dds::OpaqueSample& sample) {
  px4::DecodeError error;
  const auto o = px4::decode<msgs::VehicleOdometry_PubSubType>(sample, body_bytes("VehicleOdometry"),
                                                               release_.name, &error);
  if (!o) return layout_mismatch(topic_out("vehicle_odometry"), error.what);
  px4::Px4Odometry odometry;
  odometry.timestamp_sample_us = o->timestamp_sample();
  odometry.position_ned = o->position();
  odometry.q_frd_to_ned = o->q();
  odometry.velocity_ned = o->velocity();
  odometry.angular_velocity_frd = o->angular_velocity();
  std::optional<px4::ImuSample> imu;
  {
    std::lock_guard lock(odometry_mutex_);
    imu = odometry_to_imu_.convert(odometry);
  }
  if (!imu) return;
  pf::msg::ImuState m;
  m.vehicle_id(common_.vehicle);
  m.stamp_ns(imu->stamp_ns);
  m.seq(imu_published_.load());
  m.orientation(service::to_array(imu->orientation));
  m.omega_body(service::to_array(imu->omega_body));
  m.accel_body(service::to_array(imu->accel_body));
  if (imu_writer_.write(m)) imu_published_.fetch_add(1);
}

void Px4BridgeNode::send_heartbeat(uint64_t now_ns) {
  msgs::OffboardControlMode_ m;
  m.timestamp(now_ns / 1000ull);
  m.thrust_and_torque(true);  // the only flag: PX4 runs its control allocation alone
  heartbeat_writer_.write(m);
}

void Px4BridgeNode::send_command(const px4::Px4Command& c, uint64_t now_ns) {
  msgs::VehicleCommand_ m;
  m.timestamp(now_ns / 1000ull);
  m.param1(c.param1);
  m.param2(c.param2);
  m.command(c.command);
  m.target_system(config_.target_system);
  m.target_component(config_.target_component);
  m.source_system(config_.source_system);
  m.source_component(config_.source_component);
  m.confirmation(c.confirmation);
  m.from_external(true);
  command_writer_.write(m);
  spdlog::info("-> PX4 {} ({}) param1 {} param2 {}{}", px4::command_name(c.command), c.command, c.param1,
               c.param2, c.confirmation ? fmt::format(" (attempt {})", c.confirmation + 1) : "");
}

void Px4BridgeNode::handle_events(uint64_t now_ns) {
  for (const auto& e : supervisor_.take_events()) {
    status_due_ = true;  // PX4's state or the bridge's changed: say so at once
    if (e.warning)
      spdlog::warn("{}", e.text);
    else
      spdlog::info("{}", e.text);
    if (e.disarm_base)
      vehicle_.control(vehicle::ControlAction::Disarm, "pf-px4-bridge (" + e.text + ")", now_ns);
  }
  std::string why;
  const bool ready = supervisor_.px4_ready(now_ns, &why);
  const std::string detail =
      ready ? std::string("PX4 ") + release_.name + ": " + px4::to_string(supervisor_.phase()) : why;
  if (detail != health_detail_) {
    health_detail_ = detail;
    health_.set(ready ? pf::msg::HEALTH_READY : pf::msg::HEALTH_DEGRADED, detail);
  }
}

void Px4BridgeNode::publish_status(uint64_t now_ns, bool force) {
  const vehicle::VehicleStatus s = vehicle_.status(now_ns);
  const uint64_t period_ns = static_cast<uint64_t>(config_.status_period_s * 1e9);
  if (!force && s.version == last_status_version_ && now_ns < last_status_ns_ + period_ns) return;
  last_status_version_ = s.version;
  last_status_ns_ = now_ns;
  pf::msg::VehicleStatus m = service::to_status_message(s, common_.vehicle, now_ns);
  m.autopilot("px4 " + release_.name);
  if (const auto px4 = supervisor_.last_status()) {
    std::string why;
    m.autopilot_heard(supervisor_.px4_ready(now_ns, &why) || why.find("silent") == std::string::npos);
    m.autopilot_armed(px4->arming_state == px4::kArmingStateArmed);
    m.autopilot_mode(px4->nav_state);
    m.autopilot_mode_name(px4::nav_state_name(px4->nav_state));
    m.autopilot_failsafe(px4->failsafe);
  }
  m.bridge_state(px4::to_string(supervisor_.phase()));
  status_writer_.write(m);
}

int Px4BridgeNode::run() {
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / config_.loop_rate_hz));
  health_.set(pf::msg::HEALTH_DEGRADED, "waiting for PX4's vehicle_status");
  spdlog::info("bridging to PX4: heartbeat at {:.0f} Hz on {}; arm with pf-vehicle-ctl arm",
               config_.heartbeat_rate_hz, topic_in("offboard_control_mode"));
  while (!dds::StopSignal::requested()) {
    const uint64_t now_ns = service::wall_clock_ns();
    vehicle_.tick(now_ns);
    const uint64_t stale_cuts = vehicle_.status(now_ns).stale_cuts;
    if (stale_cuts > stale_cuts_seen_) supervisor_.commands_lost(now_ns);
    stale_cuts_seen_ = stale_cuts;
    const auto actions = supervisor_.step(now_ns);
    if (actions.send_heartbeat) send_heartbeat(now_ns);
    for (const auto& c : actions.commands) send_command(c, now_ns);
    handle_events(now_ns);
    publish_status(now_ns, status_due_);
    status_due_ = false;
    report_mismatches(now_ns);
    if (dds::StopSignal::wait_for(period)) break;
  }
  spdlog::info(
      "stopping: {} setpoint pairs published, {} withheld (PX4 not armed in OFFBOARD), {} IMU samples, {} "
      "visual odometry samples",
      setpoints_published_.load(), setpoints_withheld_.load(), imu_published_.load(),
      visual_odometry_sent_.load());
  health_.set(pf::msg::HEALTH_STOPPING, "stopping");
  return 0;
}

}  // namespace pf::px4_bridge
