#pragma once
// px4_msgs as the Micro XRCE-DDS Agent carries them: little-endian XCDR1, every primitive aligned
// to its own size (at most 8) from the start of the body, arrays contiguous, no trailing pad; a
// sample on the wire is the 4-byte encapsulation header 00 01 00 00 followed by the body.
// Written from the .msg files of px4_msgs release/1.14 and release/1.15, independently of the
// bridge's generated types, so a layout error in one cannot hide behind the same error in the other.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace pf::px4emu {

enum class Release { V1_14, V1_15 };
std::optional<Release> parse_release(const std::string& text);  // "v1.14" | "v1.15"
std::string to_string(Release r);

// Appends primitives with their natural alignment measured from the start of the body.
class CdrWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void i8(std::int8_t v) { u8(static_cast<std::uint8_t>(v)); }
  void boolean(bool v) { u8(v ? 1 : 0); }
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void i32(std::int32_t v) { put(static_cast<std::uint32_t>(v), 4); }
  void u64(std::uint64_t v) { put(v, 8); }
  void f32(float v);
  void f64(double v);
  template <std::size_t N>
  void f32s(const std::array<float, N>& v) {
    for (float x : v) f32(x);
  }
  const std::vector<std::uint8_t>& body() const { return bytes_; }

 private:
  void put(std::uint64_t v, std::size_t size);
  std::vector<std::uint8_t> bytes_;
};

// Reads what CdrWriter writes. Reading past the end throws std::out_of_range: callers check the
// size first, so that is a bug, not a wire condition.
class CdrReader {
 public:
  explicit CdrReader(std::span<const std::uint8_t> body) : body_(body) {}
  std::uint8_t u8();
  std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
  bool boolean() { return u8() != 0; }  // PX4's ucdr reads any non-zero byte as true
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::int32_t i32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(get(4))); }
  std::uint64_t u64() { return get(8); }
  float f32();
  double f64();
  template <std::size_t N>
  void f32s(std::array<float, N>& v) {
    for (float& x : v) x = f32();
  }
  std::size_t position() const { return pos_; }

 private:
  std::uint64_t get(std::size_t size);
  std::span<const std::uint8_t> body_;
  std::size_t pos_ = 0;
};

// --- messages (field order = wire order) ---

struct OffboardControlMode {
  std::uint64_t timestamp = 0;
  bool position = false, velocity = false, acceleration = false, attitude = false, body_rate = false;
  bool thrust_and_torque = false;  // v1.15
  bool direct_actuator = false;    // v1.15
  bool actuator = false;           // v1.14 only: with thrust/torque setpoints it selected the allocator
  bool any() const {
    return position || velocity || acceleration || attitude || body_rate || thrust_and_torque ||
           direct_actuator || actuator;
  }
};

// VehicleThrustSetpoint and VehicleTorqueSetpoint share this layout.
struct BodySetpoint {
  std::uint64_t timestamp = 0;
  std::uint64_t timestamp_sample = 0;
  std::array<float, 3> xyz{};  // body FRD, normalised
};

struct VehicleCommand {
  std::uint64_t timestamp = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
  double param5 = 0, param6 = 0;
  float param7 = 0;
  std::uint32_t command = 0;
  std::uint8_t target_system = 0, target_component = 0, source_system = 0;
  std::uint16_t source_component = 0;  // uint8 on v1.14
  std::uint8_t confirmation = 0;
  bool from_external = false;
};

struct VehicleCommandAck {
  std::uint64_t timestamp = 0;
  std::uint32_t command = 0;
  std::uint8_t result = 0;
  std::uint8_t result_param1 = 0;
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0;
  std::uint16_t target_component = 0;  // uint8 on v1.14
  bool from_external = false;
};

struct VehicleStatus {
  std::uint64_t timestamp = 0, armed_time = 0, takeoff_time = 0;
  std::uint8_t arming_state = 1, latest_arming_reason = 0, latest_disarming_reason = 0;
  std::uint64_t nav_state_timestamp = 0;
  std::uint8_t nav_state_user_intention = 0, nav_state = 0;
  std::uint8_t executor_in_charge = 0;                                   // v1.15
  std::uint32_t valid_nav_states_mask = 0, can_set_nav_states_mask = 0;  // v1.15
  std::uint16_t failure_detector_status = 0;
  std::uint8_t hil_state = 0, vehicle_type = 0;
  bool failsafe = false, failsafe_and_user_took_over = false;
  std::uint8_t failsafe_defer_state = 0;  // v1.15
  bool gcs_connection_lost = false;
  std::uint8_t gcs_connection_lost_counter = 0;
  bool high_latency_data_link_lost = false, is_vtol = false, is_vtol_tailsitter = false,
       in_transition_mode = false, in_transition_to_fw = false;
  std::uint8_t system_type = 0, system_id = 0, component_id = 0;
  bool safety_button_available = false, safety_off = false, power_input_valid = false, usb_connected = false,
       open_drone_id_system_present = false, open_drone_id_system_healthy = false,
       parachute_system_present = false, parachute_system_healthy = false, avoidance_system_required = false,
       avoidance_system_valid = false, rc_calibration_in_progress = false, calibration_enabled = false,
       pre_flight_checks_pass = false;
};

struct VehicleOdometry {
  std::uint64_t timestamp = 0, timestamp_sample = 0;
  std::uint8_t pose_frame = 0;
  std::array<float, 3> position{};
  std::array<float, 4> q{};  // w, x, y, z; body FRD -> pose frame
  std::uint8_t velocity_frame = 0;
  std::array<float, 3> velocity{}, angular_velocity{}, position_variance{}, orientation_variance{},
      velocity_variance{};
  std::uint8_t reset_counter = 0;
  std::int8_t quality = 0;
};

struct VehicleAttitude {
  std::uint64_t timestamp = 0, timestamp_sample = 0;
  std::array<float, 4> q{};  // FRD -> NED, w first
  std::array<float, 4> delta_q_reset{};
  std::uint8_t quat_reset_counter = 0;
};

// Bodies (no encapsulation header).
std::vector<std::uint8_t> encode(const OffboardControlMode& m, Release r);
std::vector<std::uint8_t> encode(const BodySetpoint& m, Release r);
std::vector<std::uint8_t> encode(const VehicleCommand& m, Release r);
std::vector<std::uint8_t> encode(const VehicleCommandAck& m, Release r);
std::vector<std::uint8_t> encode(const VehicleStatus& m, Release r);
std::vector<std::uint8_t> encode(const VehicleOdometry& m, Release r);
std::vector<std::uint8_t> encode(const VehicleAttitude& m, Release r);

// Decoders read exactly the layout's size from `body`; the caller checks the size (body_fits).
void decode(std::span<const std::uint8_t> body, Release r, OffboardControlMode& m);
void decode(std::span<const std::uint8_t> body, Release r, BodySetpoint& m);
void decode(std::span<const std::uint8_t> body, Release r, VehicleCommand& m);
void decode(std::span<const std::uint8_t> body, Release r, VehicleCommandAck& m);
void decode(std::span<const std::uint8_t> body, Release r, VehicleStatus& m);
void decode(std::span<const std::uint8_t> body, Release r, VehicleOdometry& m);
void decode(std::span<const std::uint8_t> body, Release r, VehicleAttitude& m);

// The layout's body size in `r`, derived from the encoder so size and layout cannot disagree.
template <class Msg>
std::size_t body_size(Release r) {
  return encode(Msg{}, r).size();
}

// A received body may carry the RTPS padding to a multiple of 4.
inline bool body_fits(std::size_t received, std::size_t expected) {
  return received >= expected && received <= (expected + 3) / 4 * 4;
}

inline constexpr std::array<std::uint8_t, 4> kEncapsulationLe{0x00, 0x01, 0x00, 0x00};

// Header + body, as an OpaqueSample carries it.
std::vector<std::uint8_t> to_sample(const std::vector<std::uint8_t>& body);

enum class SampleCheck { Ok, TooShort, BadEncapsulation, SizeMismatch };
// The body of a received sample whose header says little-endian CDR and whose body fits
// `expected` bytes; `body` is cut to exactly `expected` bytes.
SampleCheck check_sample(std::span<const std::uint8_t> sample, std::size_t expected,
                         std::span<const std::uint8_t>* body);

// Names on the wire.
std::string type_name(
    const std::string& px4_type);  // "VehicleStatus" -> "px4_msgs::msg::dds_::VehicleStatus_"
// ns "" -> "rt/fmu/<dir>/<name>"; "uav_1" -> "rt/uav_1/fmu/<dir>/<name>" (slashes around ns ignored)
std::string topic_name(const std::string& ns, const std::string& dir, const std::string& name);

}  // namespace pf::px4emu
