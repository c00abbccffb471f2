#include "px4_emulator/px4_codec.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <type_traits>

namespace pf::px4emu {

std::optional<Release> parse_release(const std::string& text) {
  if (text == "v1.14") return Release::V1_14;
  if (text == "v1.15") return Release::V1_15;
  return std::nullopt;
}

std::string to_string(Release r) { return r == Release::V1_14 ? "v1.14" : "v1.15"; }

void CdrWriter::put(std::uint64_t v, std::size_t size) {
  while (bytes_.size() % size != 0) bytes_.push_back(0);
  // Byte by byte, so the output is little-endian whatever the host is.
  for (std::size_t i = 0; i < size; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void CdrWriter::f32(float v) { put(std::bit_cast<std::uint32_t>(v), 4); }
void CdrWriter::f64(double v) { put(std::bit_cast<std::uint64_t>(v), 8); }

std::uint8_t CdrReader::u8() {
  if (pos_ >= body_.size()) throw std::out_of_range("CDR read past the end of the body");
  return body_[pos_++];
}

std::uint64_t CdrReader::get(std::size_t size) {
  pos_ = (pos_ + size - 1) / size * size;
  if (pos_ + size > body_.size()) throw std::out_of_range("CDR read past the end of the body");
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < size; ++i) v |= static_cast<std::uint64_t>(body_[pos_ + i]) << (8 * i);
  pos_ += size;
  return v;
}

float CdrReader::f32() { return std::bit_cast<float>(static_cast<std::uint32_t>(get(4))); }
double CdrReader::f64() { return std::bit_cast<double>(get(8)); }

// One function per message walks the fields for both directions, so encoder and decoder cannot
// disagree on order or types. `IO` is CdrWriter or CdrReader; the field is read into or written from.
namespace {

struct Out {
  CdrWriter& w;
  void u8(std::uint8_t v) { w.u8(v); }
  void i8(std::int8_t v) { w.i8(v); }
  void b(bool v) { w.boolean(v); }
  void u16(std::uint16_t v) { w.u16(v); }
  void u32(std::uint32_t v) { w.u32(v); }
  void i32(std::int32_t v) { w.i32(v); }
  void u64(std::uint64_t v) { w.u64(v); }
  void f32(float v) { w.f32(v); }
  void f64(double v) { w.f64(v); }
  template <std::size_t N>
  void f32s(const std::array<float, N>& v) {
    w.f32s(v);
  }
};

struct In {
  CdrReader& r;
  void u8(std::uint8_t& v) { v = r.u8(); }
  void i8(std::int8_t& v) { v = r.i8(); }
  void b(bool& v) { v = r.boolean(); }
  void u16(std::uint16_t& v) { v = r.u16(); }
  void u32(std::uint32_t& v) { v = r.u32(); }
  void i32(std::int32_t& v) { v = r.i32(); }
  void u64(std::uint64_t& v) { v = r.u64(); }
  void f32(float& v) { v = r.f32(); }
  void f64(double& v) { v = r.f64(); }
  template <std::size_t N>
  void f32s(std::array<float, N>& v) {
    r.f32s(v);
  }
};

// Fields whose width changed between releases travel through a narrower temporary.
template <class IO, class M>
void walk(IO& io, M& m, Release r, const OffboardControlMode*) {
  io.u64(m.timestamp);
  io.b(m.position);
  io.b(m.velocity);
  io.b(m.acceleration);
  io.b(m.attitude);
  io.b(m.body_rate);
  if (r == Release::V1_14) {
    io.b(m.actuator);
  } else {
    io.b(m.thrust_and_torque);
    io.b(m.direct_actuator);
  }
}

template <class IO, class M>
void walk(IO& io, M& m, Release, const BodySetpoint*) {
  io.u64(m.timestamp);
  io.u64(m.timestamp_sample);
  io.f32s(m.xyz);
}

template <class IO, class M>
void walk_u16_or_u8(IO& io, M& field, Release r) {
  if (r == Release::V1_15) {
    io.u16(field);
    return;
  }
  if constexpr (std::is_same_v<IO, Out>) {
    io.u8(static_cast<std::uint8_t>(field));
  } else {
    std::uint8_t narrow = 0;
    io.u8(narrow);
    field = narrow;
  }
}

template <class IO, class M>
void walk(IO& io, M& m, Release r, const VehicleCommand*) {
  io.u64(m.timestamp);
  io.f32(m.param1);
  io.f32(m.param2);
  io.f32(m.param3);
  io.f32(m.param4);
  io.f64(m.param5);
  io.f64(m.param6);
  io.f32(m.param7);
  io.u32(m.command);
  io.u8(m.target_system);
  io.u8(m.target_component);
  io.u8(m.source_system);
  walk_u16_or_u8(io, m.source_component, r);
  io.u8(m.confirmation);
  io.b(m.from_external);
}

template <class IO, class M>
void walk(IO& io, M& m, Release r, const VehicleCommandAck*) {
  io.u64(m.timestamp);
  io.u32(m.command);
  io.u8(m.result);
  io.u8(m.result_param1);
  io.i32(m.result_param2);
  io.u8(m.target_system);
  walk_u16_or_u8(io, m.target_component, r);
  io.b(m.from_external);
}

template <class IO, class M>
void walk(IO& io, M& m, Release r, const VehicleStatus*) {
  const bool v15 = r == Release::V1_15;
  io.u64(m.timestamp);
  io.u64(m.armed_time);
  io.u64(m.takeoff_time);
  io.u8(m.arming_state);
  io.u8(m.latest_arming_reason);
  io.u8(m.latest_disarming_reason);
  io.u64(m.nav_state_timestamp);
  io.u8(m.nav_state_user_intention);
  io.u8(m.nav_state);
  if (v15) {
    io.u8(m.executor_in_charge);
    io.u32(m.valid_nav_states_mask);
    io.u32(m.can_set_nav_states_mask);
  }
  io.u16(m.failure_detector_status);
  io.u8(m.hil_state);
  io.u8(m.vehicle_type);
  io.b(m.failsafe);
  io.b(m.failsafe_and_user_took_over);
  if (v15) io.u8(m.failsafe_defer_state);
  io.b(m.gcs_connection_lost);
  io.u8(m.gcs_connection_lost_counter);
  io.b(m.high_latency_data_link_lost);
  io.b(m.is_vtol);
  io.b(m.is_vtol_tailsitter);
  io.b(m.in_transition_mode);
  io.b(m.in_transition_to_fw);
  io.u8(m.system_type);
  io.u8(m.system_id);
  io.u8(m.component_id);
  io.b(m.safety_button_available);
  io.b(m.safety_off);
  io.b(m.power_input_valid);
  io.b(m.usb_connected);
  io.b(m.open_drone_id_system_present);
  io.b(m.open_drone_id_system_healthy);
  io.b(m.parachute_system_present);
  io.b(m.parachute_system_healthy);
  io.b(m.avoidance_system_required);
  io.b(m.avoidance_system_valid);
  io.b(m.rc_calibration_in_progress);
  io.b(m.calibration_enabled);
  io.b(m.pre_flight_checks_pass);
}

template <class IO, class M>
void walk(IO& io, M& m, Release, const VehicleOdometry*) {
  io.u64(m.timestamp);
  io.u64(m.timestamp_sample);
  io.u8(m.pose_frame);
  io.f32s(m.position);
  io.f32s(m.q);
  io.u8(m.velocity_frame);
  io.f32s(m.velocity);
  io.f32s(m.angular_velocity);
  io.f32s(m.position_variance);
  io.f32s(m.orientation_variance);
  io.f32s(m.velocity_variance);
  io.u8(m.reset_counter);
  io.i8(m.quality);
}

template <class IO, class M>
void walk(IO& io, M& m, Release, const VehicleAttitude*) {
  io.u64(m.timestamp);
  io.u64(m.timestamp_sample);
  io.f32s(m.q);
  io.f32s(m.delta_q_reset);
  io.u8(m.quat_reset_counter);
}

template <class M>
std::vector<std::uint8_t> encode_any(const M& m, Release r) {
  CdrWriter w;
  Out out{w};
  walk(out, m, r, static_cast<const M*>(nullptr));
  return w.body();
}

template <class M>
void decode_any(std::span<const std::uint8_t> body, Release r, M& m) {
  CdrReader reader(body);
  In in{reader};
  walk(in, m, r, static_cast<const M*>(nullptr));
}

}  // namespace

#define PF_PX4EMU_CODEC(M)                                                             \
  std::vector<std::uint8_t> encode(const M& m, Release r) { return encode_any(m, r); } \
  void decode(std::span<const std::uint8_t> body, Release r, M& m) { decode_any(body, r, m); }

PF_PX4EMU_CODEC(OffboardControlMode)
PF_PX4EMU_CODEC(BodySetpoint)
PF_PX4EMU_CODEC(VehicleCommand)
PF_PX4EMU_CODEC(VehicleCommandAck)
PF_PX4EMU_CODEC(VehicleStatus)
PF_PX4EMU_CODEC(VehicleOdometry)
PF_PX4EMU_CODEC(VehicleAttitude)
#undef PF_PX4EMU_CODEC

std::vector<std::uint8_t> to_sample(const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> out(kEncapsulationLe.size() + body.size());
  std::copy(kEncapsulationLe.begin(), kEncapsulationLe.end(), out.begin());
  std::copy(body.begin(), body.end(), out.begin() + static_cast<std::ptrdiff_t>(kEncapsulationLe.size()));
  return out;
}

SampleCheck check_sample(std::span<const std::uint8_t> sample, std::size_t expected,
                         std::span<const std::uint8_t>* body) {
  if (sample.size() < 4) return SampleCheck::TooShort;
  // Byte 1 is the representation id: 0x01 = CDR little-endian (0x00 would be big-endian).
  if (sample[0] != 0x00 || sample[1] != 0x01) return SampleCheck::BadEncapsulation;
  const auto rest = sample.subspan(4);
  if (!body_fits(rest.size(), expected)) return SampleCheck::SizeMismatch;
  *body = rest.first(expected);
  return SampleCheck::Ok;
}

std::string type_name(const std::string& px4_type) { return "px4_msgs::msg::dds_::" + px4_type + "_"; }

std::string topic_name(const std::string& ns, const std::string& dir, const std::string& name) {
  std::size_t b = ns.find_first_not_of('/');
  std::size_t e = ns.find_last_not_of('/');
  const std::string trimmed = b == std::string::npos ? std::string() : ns.substr(b, e - b + 1);
  return "rt/" + (trimmed.empty() ? std::string() : trimmed + "/") + "fmu/" + dir + "/" + name;
}

}  // namespace pf::px4emu
