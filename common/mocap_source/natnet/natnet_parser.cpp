#include "mocap_source/natnet/natnet_parser.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace pf::mocap_source::natnet {

namespace {

// Smallest wire size of each repeated element: what a count is checked against before anything is
// read or allocated.
constexpr size_t kFloat3 = 12;
constexpr size_t kRigidBodyRecord = 4 + 12 + 16 + 4 + 2;  // id, position, quaternion, error, params
constexpr size_t kMarkerSetMin = 1 + 4;                   // empty name, count
constexpr size_t kSkeletonMin = 4 + 4;                    // id, count
constexpr size_t kLabeledMarker = 4 + 12 + 4 + 2 + 4;     // id, position, size, params, residual
constexpr size_t kAnalogDeviceMin = 4 + 4;                // id, channel count
constexpr size_t kChannelMin = 4;                         // frame count
constexpr size_t kCString = 1;
constexpr size_t kServerInfoBase = 256 + 4 + 4;

// Model definition types (NATNET.md "Handshake").
constexpr int32_t kTypeMarkerSet = 0, kTypeRigidBody = 1, kTypeSkeleton = 2, kTypeForcePlate = 3,
                  kTypeDevice = 4, kTypeCamera = 5;

// A bounds-checked little-endian cursor over [p, p + n). Every read either succeeds completely or
// fails without moving.
class Cursor {
 public:
  Cursor(const uint8_t* p, size_t n) : p_(p), n_(n) {}

  size_t left() const { return n_ - pos_; }
  size_t pos() const { return pos_; }
  const uint8_t* here() const { return p_ + pos_; }

  bool skip(size_t k) {
    if (k > left()) return false;
    pos_ += k;
    return true;
  }
  bool u8(uint8_t& v) {
    if (left() < 1) return false;
    v = p_[pos_++];
    return true;
  }
  bool u16(uint16_t& v) {
    uint64_t x;
    if (!le(2, x)) return false;
    v = static_cast<uint16_t>(x);
    return true;
  }
  bool i16(int16_t& v) {
    uint16_t x;
    if (!u16(x)) return false;
    v = static_cast<int16_t>(x);
    return true;
  }
  bool u32(uint32_t& v) {
    uint64_t x;
    if (!le(4, x)) return false;
    v = static_cast<uint32_t>(x);
    return true;
  }
  bool i32(int32_t& v) {
    uint32_t x;
    if (!u32(x)) return false;
    v = static_cast<int32_t>(x);
    return true;
  }
  bool u64(uint64_t& v) { return le(8, v); }
  bool f32(float& v) {
    uint32_t x;
    if (!u32(x)) return false;
    v = std::bit_cast<float>(x);
    return true;
  }
  bool f64(double& v) {
    uint64_t x;
    if (!u64(x)) return false;
    v = std::bit_cast<double>(x);
    return true;
  }
  // A NUL-terminated string that must end inside the data; `out` may be null (skip).
  bool cstring(std::string* out) {
    const void* nul = std::memchr(here(), 0, left());
    if (nul == nullptr) return false;
    const size_t len = static_cast<size_t>(static_cast<const uint8_t*>(nul) - here());
    if (out != nullptr) out->assign(reinterpret_cast<const char*>(here()), len);
    pos_ += len + 1;
    return true;
  }

 private:
  bool le(size_t k, uint64_t& v) {
    if (left() < k) return false;
    v = 0;
    for (size_t i = 0; i < k; ++i) v |= static_cast<uint64_t>(p_[pos_ + i]) << (8 * i);
    pos_ += k;
    return true;
  }

  const uint8_t* p_;
  size_t n_;
  size_t pos_ = 0;
};

#define PF_NATNET_TRY(expr)                                              \
  do {                                                                   \
    if (const ParseError e_ = (expr); e_ != ParseError::None) return e_; \
  } while (0)
#define PF_NATNET_NEED(expr)                   \
  do {                                         \
    if (!(expr)) return ParseError::Truncated; \
  } while (0)

// A count read from the wire, checked against what could follow it: negative or beyond any packet
// -> HugeCount, beyond what is left of this one -> Truncated.
ParseError check_count(int32_t n, size_t min_element_bytes, size_t left) {
  if (n < 0) return ParseError::HugeCount;
  const uint64_t need = static_cast<uint64_t>(n) * min_element_bytes;
  if (need > kMaxPayloadBytes) return ParseError::HugeCount;
  if (need > left) return ParseError::Truncated;
  return ParseError::None;
}
ParseError read_count(Cursor& c, size_t min_element_bytes, int32_t& n) {
  PF_NATNET_NEED(c.i32(n));
  return check_count(n, min_element_bytes, c.left());
}

// One list: `int32 count`, from 4.1 `int32 byte_count`, then the entries, parsed by
// `entries(Cursor&, int32_t count)`. With a byte count the entries are parsed from a cursor limited to
// those bytes, which they must fill exactly; anything that does not fit there (a count too large for
// it, an entry running out) is the byte count disagreeing with the data: BadSize.
template <typename F>
ParseError list(Cursor& c, bool byte_counted, size_t min_element_bytes, F&& entries) {
  int32_t n;
  PF_NATNET_NEED(c.i32(n));
  if (!byte_counted) {
    PF_NATNET_TRY(check_count(n, min_element_bytes, c.left()));
    return entries(c, n);
  }
  int32_t bytes;
  PF_NATNET_NEED(c.i32(bytes));
  if (bytes < 0 || static_cast<size_t>(bytes) > c.left()) return ParseError::BadSize;
  Cursor sub(c.here(), static_cast<size_t>(bytes));
  ParseError e = check_count(n, min_element_bytes, sub.left());
  if (e == ParseError::None) e = entries(sub, n);
  if (e == ParseError::Truncated) return ParseError::BadSize;
  if (e != ParseError::None) return e;
  if (sub.left() != 0) return ParseError::BadSize;
  c.skip(static_cast<size_t>(bytes));
  return ParseError::None;
}

ParseError expect_message(const uint8_t* bytes, size_t size, uint16_t id) {
  Header h;
  PF_NATNET_TRY(parse_header(bytes, size, h));
  if (h.id != id) return ParseError::UnknownMessage;
  return ParseError::None;
}

bool finite3(float a, float b, float c) { return std::isfinite(a) && std::isfinite(b) && std::isfinite(c); }

// ---- frame entries (the list's count already read) ----

ParseError marker_sets(Cursor& c, int32_t n) {
  for (int32_t i = 0; i < n; ++i) {
    PF_NATNET_NEED(c.cstring(nullptr));
    int32_t markers;
    PF_NATNET_TRY(read_count(c, kFloat3, markers));
    c.skip(static_cast<size_t>(markers) * kFloat3);  // checked by read_count
  }
  return ParseError::None;
}

auto fixed_entries(size_t element_bytes) {
  return [element_bytes](Cursor& c, int32_t n) {
    c.skip(static_cast<size_t>(n) * element_bytes);  // checked against left() by list()
    return ParseError::None;
  };
}

ParseError read_rigid_body(Cursor& c, RigidBody& rb) {
  int32_t id;
  float x, y, z, qx, qy, qz, qw, err;
  int16_t params;
  PF_NATNET_NEED(c.i32(id) && c.f32(x) && c.f32(y) && c.f32(z) && c.f32(qx) && c.f32(qy) && c.f32(qz) &&
                 c.f32(qw) && c.f32(err) && c.i16(params));
  rb = RigidBody{};
  rb.id = id;
  rb.tracked = (params & 0x1) != 0;
  rb.mean_error_m = std::isfinite(err) ? static_cast<double>(err) : 0.0;
  if (!(finite3(x, y, z) && finite3(qx, qy, qz) && std::isfinite(qw))) {
    if (rb.tracked) return ParseError::NotFinite;
    return ParseError::None;  // untracked: the pose is meaningless anyway, left at zero / identity
  }
  rb.position = Eigen::Vector3d(x, y, z);
  Eigen::Quaterniond q(qw, qx, qy, qz);  // wire: x, y, z, w (scalar last); Eigen's constructor: w first
  const double norm = q.norm();
  if (std::isfinite(norm) && norm > 1e-12) q.coeffs() /= norm;
  rb.orientation = q;
  return ParseError::None;
}

auto rigid_bodies(std::vector<RigidBody>& out) {
  return [&out](Cursor& c, int32_t n) {
    out.reserve(static_cast<size_t>(n));  // n records of 38 bytes are known to be there
    for (int32_t i = 0; i < n; ++i) {
      RigidBody rb;
      PF_NATNET_TRY(read_rigid_body(c, rb));
      out.push_back(std::move(rb));
    }
    return ParseError::None;
  };
}

ParseError skeletons(Cursor& c, int32_t n) {
  for (int32_t i = 0; i < n; ++i) {
    PF_NATNET_NEED(c.skip(4));  // skeleton id
    int32_t bones;
    PF_NATNET_TRY(read_count(c, kRigidBodyRecord, bones));
    c.skip(static_cast<size_t>(bones) * kRigidBodyRecord);  // bones are not top-level bodies: ignored
  }
  return ParseError::None;
}

// Force plates and devices: { int32 id; int32 n_channels; n_channels x (int32 n; n x float) }.
ParseError analog_devices(Cursor& c, int32_t n) {
  for (int32_t i = 0; i < n; ++i) {
    PF_NATNET_NEED(c.skip(4));  // id
    int32_t channels;
    PF_NATNET_TRY(read_count(c, kChannelMin, channels));
    for (int32_t k = 0; k < channels; ++k) {
      int32_t values;
      PF_NATNET_TRY(read_count(c, 4, values));
      c.skip(static_cast<size_t>(values) * 4);
    }
  }
  return ParseError::None;
}

// Assets (4.1+): only their byte count is known to us; the count itself is not checked against them.
ParseError skip_rest(Cursor& c, int32_t) {
  c.skip(c.left());
  return ParseError::None;
}

// ---- model definitions ----

ParseError cstrings(Cursor& c, int32_t n) {
  for (int32_t i = 0; i < n; ++i) PF_NATNET_NEED(c.cstring(nullptr));
  return ParseError::None;
}

ParseError marker_set_description(Cursor& c) {
  PF_NATNET_NEED(c.cstring(nullptr));
  int32_t n;
  PF_NATNET_TRY(read_count(c, kCString, n));
  return cstrings(c, n);
}

// cstring name; int32 id; int32 parent; float offset[3]; 3.0+: int32 n, n x float[3], n x int32;
// 4.0+: n x cstring.
ParseError rigid_body_description(Cursor& c, uint8_t major, RigidBodyDescription* out) {
  std::string name;
  int32_t id, parent;
  PF_NATNET_NEED(c.cstring(out != nullptr ? &name : nullptr) && c.i32(id) && c.i32(parent) &&
                 c.skip(kFloat3));
  int32_t markers;
  const size_t per_marker = kFloat3 + 4 + (major >= 4 ? kCString : 0);
  PF_NATNET_TRY(read_count(c, per_marker, markers));
  c.skip(static_cast<size_t>(markers) * (kFloat3 + 4));
  if (major >= 4) PF_NATNET_TRY(cstrings(c, markers));
  if (out != nullptr) *out = RigidBodyDescription{std::move(name), id, parent};
  return ParseError::None;
}

ParseError skeleton_description(Cursor& c, uint8_t major) {
  PF_NATNET_NEED(c.cstring(nullptr) && c.skip(4));  // name, id
  int32_t bones;
  const size_t bone_min = kCString + 4 + 4 + kFloat3 + 4;
  PF_NATNET_TRY(read_count(c, bone_min, bones));
  for (int32_t i = 0; i < bones; ++i) PF_NATNET_TRY(rigid_body_description(c, major, nullptr));
  return ParseError::None;
}

// int32 id; cstring serial; float width, length; float origin[3]; float cal[12][12];
// float corners[4][3]; int32 plate_type; int32 channel_data_type; int32 n; n x cstring.
ParseError force_plate_description(Cursor& c) {
  PF_NATNET_NEED(c.skip(4) && c.cstring(nullptr) && c.skip(4 * (2 + 3 + 144 + 12) + 4 + 4));
  int32_t channels;
  PF_NATNET_TRY(read_count(c, kCString, channels));
  return cstrings(c, channels);
}

// int32 id; cstring name; cstring serial; int32 device_type; int32 channel_data_type; int32 n;
// n x cstring.
ParseError device_description(Cursor& c) {
  PF_NATNET_NEED(c.skip(4) && c.cstring(nullptr) && c.cstring(nullptr) && c.skip(4 + 4));
  int32_t channels;
  PF_NATNET_TRY(read_count(c, kCString, channels));
  return cstrings(c, channels);
}

// cstring name; float position[3]; float orientation[4].
ParseError camera_description(Cursor& c) {
  PF_NATNET_NEED(c.cstring(nullptr) && c.skip(kFloat3 + 16));
  return ParseError::None;
}

}  // namespace

bool is_known_message(uint16_t id) { return id <= kDiscovery || id == kUnrecognizedRequest; }

ParseError parse_header(const uint8_t* bytes, size_t size, Header& h) {
  if (bytes == nullptr || size < kHeaderBytes) return ParseError::Truncated;
  h.id = static_cast<uint16_t>(bytes[0] | (bytes[1] << 8));
  h.payload_bytes = static_cast<uint16_t>(bytes[2] | (bytes[3] << 8));
  if (h.payload_bytes > kMaxPayloadBytes) return ParseError::BadSize;
  if (size - kHeaderBytes < h.payload_bytes) return ParseError::Truncated;
  if (size - kHeaderBytes > h.payload_bytes) return ParseError::BadSize;
  return ParseError::None;
}

bool supported_version(uint8_t major, uint8_t minor) { return major == 3 || (major == 4 && minor <= 1); }
bool has_byte_counts(uint8_t major, uint8_t minor) { return major > 4 || (major == 4 && minor >= 1); }

ParseError parse_server_info(const uint8_t* bytes, size_t size, ServerInfo& out) {
  out = ServerInfo{};
  PF_NATNET_TRY(expect_message(bytes, size, kServerInfo));
  Cursor c(bytes + kHeaderBytes, size - kHeaderBytes);
  if (c.left() < kServerInfoBase) return ParseError::Truncated;
  const char* name = reinterpret_cast<const char*>(c.here());
  out.app_name.assign(name, strnlen(name, 256));
  c.skip(256);
  for (auto& v : out.app_version) c.u8(v);
  for (auto& v : out.natnet_version) c.u8(v);
  if (out.natnet_version[0] >= 3) {
    uint8_t multicast = 0;
    PF_NATNET_NEED(c.u64(out.clock_frequency_hz) && c.u16(out.data_port) && c.u8(multicast) &&
                   c.left() >= out.multicast_group.size());
    out.multicast = multicast != 0;
    for (auto& v : out.multicast_group) c.u8(v);
  }
  return ParseError::None;  // a padded struct may follow: nothing else is defined there
}

namespace {

// One model definition of `type`, from `c` (limited to its byte count from 4.1). `known` tells the
// caller whether the type was recognised.
ParseError dataset(Cursor& c, int32_t type, uint8_t major, std::vector<RigidBodyDescription>& out,
                   bool& known) {
  known = true;
  switch (type) {
    case kTypeMarkerSet:
      return marker_set_description(c);
    case kTypeRigidBody: {
      RigidBodyDescription d;
      PF_NATNET_TRY(rigid_body_description(c, major, &d));
      out.push_back(std::move(d));
      return ParseError::None;
    }
    case kTypeSkeleton:
      return skeleton_description(c, major);
    case kTypeForcePlate:
      return force_plate_description(c);
    case kTypeDevice:
      return device_description(c);
    case kTypeCamera:
      return camera_description(c);
    default:
      known = false;
      return ParseError::UnknownMessage;
  }
}

}  // namespace

ParseError parse_model_definitions(const uint8_t* bytes, size_t size, uint8_t major, uint8_t minor,
                                   std::vector<RigidBodyDescription>& out) {
  out.clear();
  PF_NATNET_TRY(expect_message(bytes, size, kModelDef));
  if (!supported_version(major, minor)) return ParseError::BadVersion;
  const bool byte_counts = has_byte_counts(major, minor);
  Cursor c(bytes + kHeaderBytes, size - kHeaderBytes);
  int32_t n;
  PF_NATNET_TRY(read_count(c, byte_counts ? 8 : 4, n));
  for (int32_t i = 0; i < n; ++i) {
    int32_t type;
    PF_NATNET_NEED(c.i32(type));
    bool known = false;
    if (!byte_counts) {
      PF_NATNET_TRY(dataset(c, type, major, out, known));
      continue;
    }
    int32_t length;
    PF_NATNET_NEED(c.i32(length));
    if (length < 0 || static_cast<size_t>(length) > c.left()) return ParseError::BadSize;
    Cursor sub(c.here(), static_cast<size_t>(length));
    c.skip(static_cast<size_t>(length));
    const ParseError e = dataset(sub, type, major, out, known);
    if (!known) continue;  // skipped by its byte count
    if (e == ParseError::Truncated) return ParseError::BadSize;
    if (e != ParseError::None) return e;
    if (sub.left() != 0) return ParseError::BadSize;
  }
  if (c.left() != 0) return ParseError::BadSize;
  return ParseError::None;
}

ParseError parse_frame(const uint8_t* bytes, size_t size, uint8_t major, uint8_t minor, FrameOfData& out) {
  out = FrameOfData{};
  PF_NATNET_TRY(expect_message(bytes, size, kFrameOfData));
  if (!supported_version(major, minor)) return ParseError::BadVersion;
  const bool bc = has_byte_counts(major, minor);
  Cursor c(bytes + kHeaderBytes, size - kHeaderBytes);

  PF_NATNET_NEED(c.i32(out.frame_number));
  PF_NATNET_TRY(list(c, bc, kMarkerSetMin, marker_sets));
  PF_NATNET_TRY(list(c, bc, kFloat3, fixed_entries(kFloat3)));  // other (legacy unlabeled) markers
  PF_NATNET_TRY(list(c, bc, kRigidBodyRecord, rigid_bodies(out.bodies)));
  PF_NATNET_TRY(list(c, bc, kSkeletonMin, skeletons));
  if (bc) PF_NATNET_TRY(list(c, true, 1, skip_rest));  // assets
  PF_NATNET_TRY(list(c, bc, kLabeledMarker, fixed_entries(kLabeledMarker)));
  PF_NATNET_TRY(list(c, bc, kAnalogDeviceMin, analog_devices));  // force plates
  PF_NATNET_TRY(list(c, bc, kAnalogDeviceMin, analog_devices));  // devices

  int32_t end_of_data;
  PF_NATNET_NEED(c.u32(out.timecode) && c.u32(out.timecode_subframe) && c.f64(out.timestamp_s) &&
                 c.u64(out.mid_exposure_ticks) && c.u64(out.data_received_ticks) &&
                 c.u64(out.transmit_ticks));
  if (bc) PF_NATNET_NEED(c.u32(out.precision_timestamp_s) && c.u32(out.precision_timestamp_frac));
  PF_NATNET_NEED(c.i16(out.frame_params) && c.i32(end_of_data));
  if (c.left() != 0) return ParseError::BadSize;
  if (!std::isfinite(out.timestamp_s)) return ParseError::NotFinite;
  return ParseError::None;
}

std::optional<double> system_latency_s(const FrameOfData& f, uint64_t clock_frequency_hz) {
  if (clock_frequency_hz == 0 || f.mid_exposure_ticks == 0 || f.transmit_ticks == 0 ||
      f.transmit_ticks < f.mid_exposure_ticks)
    return std::nullopt;
  return static_cast<double>(f.transmit_ticks - f.mid_exposure_ticks) /
         static_cast<double>(clock_frequency_hz);
}

}  // namespace pf::mocap_source::natnet

#undef PF_NATNET_TRY
#undef PF_NATNET_NEED
