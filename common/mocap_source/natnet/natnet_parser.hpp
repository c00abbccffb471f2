#pragma once
// OptiTrack NatNet packets decoded from bytes, written from the protocol facts in
// shared/protocols/NATNET.md. No sockets here (see natnet_client.hpp): every function takes one whole
// datagram (the 4-byte header included) and answers a ParseError, never throws, never reads past
// `size` and never allocates more than the packet itself could describe.
//
// Versions: NatNet 3.0, 3.1 (any 3.x) and 4.0, 4.1 are decoded. Anything below 3.0 and anything above
// 4.1 (4.2+, 5.x) is BadVersion: NatNet 4.2 is known to change the rigid-body description (an
// orientation follows the offset), and a layout we have not been told about is refused rather than
// guessed at. Motive can stream an older bitstream (its "Bitstream Version" streaming setting).
//
// Strictness: a datagram must be exactly header + payload_bytes long, and a FRAMEOFDATA or MODELDEF
// payload must end exactly where its last field ends (BadSize otherwise); SERVERINFO tolerates
// trailing bytes (a padded struct) since nothing follows its fields. From 4.1 every list's byte count
// must match the bytes its entries take (BadSize otherwise).
//
// Error meanings (see ParseError): HugeCount = a count that no NatNet packet (max payload 65503 B)
// could hold, or a negative one; Truncated = the packet is shorter than its header or its counts say;
// BadSize = a size field disagrees with the data; NotFinite = NaN/inf in a tracked rigid body's pose
// or in the timestamp; UnknownMessage = another message id, or an unknown model type before 4.1.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mocap_source/frame.hpp"

namespace pf::mocap_source::natnet {

// Message ids (NATNET.md "Transport").
inline constexpr uint16_t kConnect = 0, kServerInfo = 1, kRequest = 2, kResponse = 3, kRequestModelDef = 4,
                          kModelDef = 5, kRequestFrameOfData = 6, kFrameOfData = 7, kMessageString = 8,
                          kDisconnect = 9, kKeepAlive = 10, kDisconnectByTimeout = 11, kEchoRequest = 12,
                          kEchoResponse = 13, kDiscovery = 14, kUnrecognizedRequest = 100;
// Whether `id` is one of the message ids above.
bool is_known_message(uint16_t id);

inline constexpr size_t kHeaderBytes = 4;
inline constexpr size_t kMaxPayloadBytes = 65503;  // UDP/IPv4 maximum minus the header
inline constexpr uint16_t kDefaultCommandPort = 1510, kDefaultDataPort = 1511;

struct Header {
  uint16_t id = 0;
  uint16_t payload_bytes = 0;
};
// Reads the header and checks it against the datagram: shorter than 4 bytes or than 4 + payload_bytes
// -> Truncated; payload_bytes > kMaxPayloadBytes or a datagram longer than 4 + payload_bytes ->
// BadSize. `h` is filled whenever at least 4 bytes are there.
ParseError parse_header(const uint8_t* bytes, size_t size, Header& h);

// Whether this parser decodes frames and model definitions of that NatNet version.
bool supported_version(uint8_t major, uint8_t minor);
// Whether lists carry a byte count after their count (4.1+).
bool has_byte_counts(uint8_t major, uint8_t minor);

struct ServerInfo {
  std::string app_name;
  std::array<uint8_t, 4> app_version{};
  std::array<uint8_t, 4> natnet_version{};  // [0] major, [1] minor: drives everything below
  uint64_t clock_frequency_hz = 0;          // 0 before NatNet 3
  uint16_t data_port = 0;
  bool multicast = false;
  std::array<uint8_t, 4> multicast_group{};
};
// SERVERINFO (id 1). The 3.0+ fields are read when natnet_version says 3 or more (left zero
// otherwise); the version itself is not judged here (the client does).
ParseError parse_server_info(const uint8_t* bytes, size_t size, ServerInfo& out);

struct RigidBodyDescription {
  std::string name;
  int32_t id = -1;
  int32_t parent_id = -1;
};
// MODELDEF (id 5): the top-level rigid bodies, in packet order. Marker sets, skeletons (their bones
// are not top-level bodies and are not returned), force plates, devices and cameras are walked and
// skipped; from 4.1 any other type is skipped by its byte count, before 4.1 it is UnknownMessage.
// `out` is cleared first and holds a partial list after an error.
ParseError parse_model_definitions(const uint8_t* bytes, size_t size, uint8_t major, uint8_t minor,
                                   std::vector<RigidBodyDescription>& out);

struct FrameOfData {
  int32_t frame_number = 0;
  // Top-level rigid bodies in packet order: name empty, id set, tracked from params bit 0, pose in the
  // system's axes (quaternion taken from scalar-last and normalised). An untracked body with a
  // non-finite pose is delivered untracked with a zero position and identity orientation.
  std::vector<RigidBody> bodies;
  uint32_t timecode = 0, timecode_subframe = 0;
  double timestamp_s = 0.0;  // the server's frame timestamp
  uint64_t mid_exposure_ticks = 0, data_received_ticks = 0, transmit_ticks = 0;  // host clock ticks
  uint32_t precision_timestamp_s = 0, precision_timestamp_frac = 0;              // 4.1+, 0 if unused
  int16_t frame_params = 0;  // bit 0: Motive recording; bit 1: model list changed

  bool recording() const { return (frame_params & 0x1) != 0; }
  bool model_changed() const { return (frame_params & 0x2) != 0; }
};
// FRAMEOFDATA (id 7) of NatNet `major.minor` (from SERVERINFO). Walks every section (marker sets,
// other markers, rigid bodies, skeletons, assets (4.1+), labeled markers, force plates, devices, the
// trailer). `out` is reset first; after an error its content is unspecified.
ParseError parse_frame(const uint8_t* bytes, size_t size, uint8_t major, uint8_t minor, FrameOfData& out);

// System latency (camera mid-exposure -> transmit) in seconds; nullopt when the frequency or either
// tick count is 0, or transmit precedes mid-exposure.
std::optional<double> system_latency_s(const FrameOfData& f, uint64_t clock_frequency_hz);

}  // namespace pf::mocap_source::natnet
