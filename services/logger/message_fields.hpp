#pragma once
// The one place that knows each message's fields, in IDL order (idl/passiflight.idl). Every
// output format (CSV header, CSV row, ...) is a visitor over this, so a field added to the IDL
// needs one line here and every format follows.
#include "passiflight.h"

namespace pf::logger {

template <class V>
void visit_fields(const pf::msg::MocapPose& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("stamp_ns", m.stamp_ns());
  v("frame_number", m.frame_number());
  v("tracking_valid", m.tracking_valid());
  v("position", m.position());
  v("orientation", m.orientation());
  v("velocity", m.velocity());
}

template <class V>
void visit_fields(const pf::msg::ImuState& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("stamp_ns", m.stamp_ns());
  v("seq", m.seq());
  v("orientation", m.orientation());
  v("omega_body", m.omega_body());
  v("accel_body", m.accel_body());
}

template <class V>
void visit_fields(const pf::msg::Setpoint& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("source", m.source());
  v("stamp_ns", m.stamp_ns());
  v("seq", m.seq());
  v("position", m.position());
  v("velocity", m.velocity());
  v("yaw", m.yaw());
  v("priority", m.priority());
  v("released", m.released());
}

template <class V>
void visit_fields(const pf::msg::ActuatorCommand& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("stamp_ns", m.stamp_ns());
  v("state_stamp_ns", m.state_stamp_ns());
  v("seq", m.seq());
  v("thrust", m.thrust());
  v("torque_body", m.torque_body());
  v("controller_mode", m.controller_mode());
  v("inputs_fresh", m.inputs_fresh());
}

template <class V>
void visit_fields(const pf::msg::ControllerStatus& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("stamp_ns", m.stamp_ns());
  v("mode", m.mode());
  v("force_world", m.force_world());
  v("q_desired", m.q_desired());
  v("omega_desired", m.omega_desired());
  v("thrust", m.thrust());
  v("position_error", m.position_error());
  v("velocity_error", m.velocity_error());
  v("attitude_error", m.attitude_error());
  v("setpoints_rejected", m.setpoints_rejected());
  v("inputs_fresh", m.inputs_fresh());
  v("pose_late", m.pose_late());
  v("mode_reason", m.mode_reason());
  v("setpoint_source", m.setpoint_source());
  v("reference_position", m.reference_position());
  v("reference_velocity", m.reference_velocity());
  v("reference_yaw", m.reference_yaw());
}

template <class V>
void visit_fields(const pf::msg::VehicleControl& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("stamp_ns", m.stamp_ns());
  v("seq", m.seq());
  v("action", m.action());
  v("sender", m.sender());
}

template <class V>
void visit_fields(const pf::msg::VehicleStatus& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("stamp_ns", m.stamp_ns());
  v("arming", m.arming());
  v("motors_on", m.motors_on());
  v("command_fresh", m.command_fresh());
  v("commands_late", m.commands_late());
  v("armable", m.armable());
  v("commands_accepted", m.commands_accepted());
  v("commands_refused", m.commands_refused());
  v("commands_clamped", m.commands_clamped());
  v("deadline_misses", m.deadline_misses());
  v("stale_cuts", m.stale_cuts());
  v("last_control_sender", m.last_control_sender());
  v("reason", m.reason());
  v("not_armable", m.not_armable());
  v("autopilot", m.autopilot());
  v("autopilot_heard", m.autopilot_heard());
  v("autopilot_armed", m.autopilot_armed());
  v("autopilot_mode", m.autopilot_mode());
  v("autopilot_mode_name", m.autopilot_mode_name());
  v("autopilot_failsafe", m.autopilot_failsafe());
  v("bridge_state", m.bridge_state());
}

template <class V>
void visit_fields(const pf::msg::SimTruth& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("stamp_ns", m.stamp_ns());
  v("step", m.step());
  v("position", m.position());
  v("velocity", m.velocity());
  v("orientation", m.orientation());
  v("omega_body", m.omega_body());
  v("thrust", m.thrust());
  v("torque_body", m.torque_body());
}

template <class V>
void visit_fields(const pf::msg::JoystickRaw& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("stamp_ns", m.stamp_ns());
  v("device", m.device());
  v("axes", m.axes());
  v("buttons", m.buttons());
  v("connected", m.connected());
}

template <class V>
void visit_fields(const pf::msg::NodeHealth& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("node", m.node());
  v("stamp_ns", m.stamp_ns());
  v("state", m.state());
  v("pid", m.pid());
  v("detail", m.detail());
}

template <class V>
void visit_fields(const pf::msg::LockstepClock& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("step", m.step());
  v("stamp_ns", m.stamp_ns());
  v("phase", m.phase());
  v("imu_count", m.imu_count());
  v("command_count", m.command_count());
  v("status_count", m.status_count());
  v("sensors", m.sensors());
  v("sensor_topics", m.sensor_topics());
  v("published", m.published());
  v("asked", m.asked());
  v("lookahead", m.lookahead());
}

template <class V>
void visit_fields(const pf::msg::LockstepAck& m, V& v) {
  v("vehicle_id", m.vehicle_id());
  v("node", m.node());
  v("step", m.step());
  v("published_count", m.published_count());
  v("topic", m.topic());
  v("next_publish_ns", m.next_publish_ns());
  v("volunteers", m.volunteers());
  v("promised_frames", m.promised_frames());
  v("frame_period_ns", m.frame_period_ns());
}

}  // namespace pf::logger
