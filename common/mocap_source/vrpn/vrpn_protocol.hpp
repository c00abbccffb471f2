#pragma once
// VRPN over TCP, as much of it as a tracker client needs: the magic cookie, the message framing,
// the sender/type descriptions that name the ids, and "vrpn_Tracker Pos_Quat". Decoding never
// throws and never trusts a length before checking it; written here from the facts below (no VRPN
// code is used or copied).
//
// Sources: VRPN sources, github:vrpn/vrpn at 893c7496 (2026-03-31), files named per fact:
//   [C] vrpn_Connection.C  [H] vrpn_Connection.h  [T] vrpn_Tracker.C  [S] vrpn_Shared.{h,C}
//   [K] vrpn_Configure.h   [B] vrpn_BaseClass.C
// All integers and doubles on the wire are big-endian ("network order": htonl, vrpn_htond [S]).
//
// 1. Magic cookie: 24 bytes, written by BOTH sides right after the TCP connection is up (server:
//    on accept; client: after connect) and read by both before anything else
//    (setup_new_connection, finish_new_connection_setup [C]). vrpn_COOKIE_SIZE = vrpn_MAGICLEN 16 +
//    vrpn_ALIGN 8 [C]. Contents (write_vrpn_cookie: snprintf "%.16s  %c" [C]):
//      [0..16)  "vrpn: ver. 07.38"  (vrpn_MAGIC [C]; minor 38 at HEAD)
//      [16..18) two spaces
//      [18]     log mode the sender asks the peer to use, '0'..'3' (none/incoming/outgoing/both);
//               a receiver refuses any other value [C finish_new_connection_setup]
//      [19]     '\0' (snprintf terminator), [20..24) '\0' (buffer zeroed before writing)
//    Check (check_vrpn_cookie [C]): everything up to and including the LAST '.' must match, i.e.
//    "vrpn: ver. 07." (14 bytes): another minor version still connects, another major does not.
//    Here: bytes [0,14) must be "vrpn: ver. 07." and byte 18 in '0'..'3', else BadVersion
//    (the stream is then unusable). We send log mode '0' (no remote logging).
//
// 2. Message = 24-byte header + payload + padding (marshall_message, getOneTCPMessage [C]):
//      [0..4)   uint32 length = 24 + payload length (the header's own padded size plus the payload,
//               WITHOUT the payload's padding: "the packet header len field does not include the
//               padding bytes, these are inferred on the other side" [C])
//      [4..8)   uint32 msg_time.tv_sec   (sender's gettimeofday: the SERVER's clock for tracker data)
//      [8..12)  uint32 msg_time.tv_usec
//      [12..16) int32  sender id (the sending side's own id; see descriptions)
//      [16..20) int32  type id (>= 0 user types, < 0 system types)
//      [20..24) uint32 sequence number ("not officially part of the header", only for sniffers;
//               sits in the header's alignment padding: 5 * 4 = 20 bytes rounded up to vrpn_ALIGN 8)
//      [24..24+p)       payload, p = length - 24
//      [24+p..24+ceil8(p)) padding to a multiple of vrpn_ALIGN = 8 [H], content unspecified
//    The receiver's TCP buffer is vrpn_CONNECTION_TCP_BUFLEN = 64000 bytes [H] and a message whose
//    padded payload exceeds it is refused ("Message too long" [C]), so 24 <= length <= 24 + 64000.
//    Here: length < 24 or payload > 64000 -> BadSize, and the stream is unrecoverable (nothing
//    tells where the next message starts); nothing is allocated before this check.
//
// 3. System types [H]: -1 SENDER_DESCRIPTION, -2 TYPE_DESCRIPTION, -3 UDP_DESCRIPTION,
//    -4 LOG_DESCRIPTION, -5 DISCONNECT_MESSAGE. A description (pack_sender_description,
//    pack_type_description [C]) carries the id being described in the header's SENDER field, and
//    the payload
//      [0..4)   uint32 n = strlen(name) + 1  (the terminating '\0' is counted and sent)
//      [4..4+n) the name and its '\0'
//    The receiver refuses payloads longer than vrpn_CNAME_LENGTH = 100 [H handle_*_message [C]].
//    Ids are indices into tables of vrpn_CONNECTION_MAX_SENDERS/TYPES = 2000 entries [H].
//    Here: payload < 4 -> Truncated; payload > 100, n == 0 or an empty name -> BadSize;
//    n > payload - 4 -> HugeCount; id outside [0, 2000) -> HugeCount; these skip one message only.
//    Ids are the SENDING side's: every later message names its sender/type by them, so the decoder
//    maps remote id -> name (newRemoteSender/newRemoteType [C]); -3..-5 are accepted and ignored,
//    other negative types and user types never described -> UnknownMessage.
//
// 4. "vrpn_Tracker Pos_Quat" payload, 64 bytes (vrpn_Tracker::encode_to [T]):
//      [0..4)   int32 sensor
//      [4..8)   int32 padding ("just to take up space to align": VRPN writes the sensor again)
//      [8..32)  float64 pos[3]  x, y, z
//      [32..64) float64 quat[4] x, y, z, w   (w last; vrpn_Tracker_Remote::handle_change_message)
//    The remote refuses any other payload length [T]. Here: < 64 -> Truncated, > 64 -> BadSize,
//    a NaN/inf among the 7 doubles -> NotFinite. The quaternion is passed on as sent.
//    The sender id names the device ("Tracker0" of "Tracker0@host", vrpn_BaseClass::
//    register_senders [B]); servers send these with class LOW_LATENCY, which goes over TCP when no
//    UDP channel exists, i.e. for a TCP-only connection (vrpn_Endpoint_IP::pack_message [C]).
#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "mocap_source/frame.hpp"

namespace pf::mocap_source::vrpn {

inline constexpr size_t kAlign = 8;
inline constexpr size_t kCookieSize = 24;
inline constexpr std::string_view kMagic = "vrpn: ver. 07.38";     // what we send
inline constexpr std::string_view kMagicMajor = "vrpn: ver. 07.";  // what we require
inline constexpr size_t kHeaderSize = 24;
inline constexpr size_t kMaxPayload = 64000;
inline constexpr size_t kMaxDescriptionPayload = 100;
inline constexpr int32_t kMaxIds = 2000;

inline constexpr int32_t kSenderDescription = -1;
inline constexpr int32_t kTypeDescription = -2;
inline constexpr int32_t kUdpDescription = -3;
inline constexpr int32_t kLogDescription = -4;
inline constexpr int32_t kDisconnectMessage = -5;

inline constexpr std::string_view kPosQuatType = "vrpn_Tracker Pos_Quat";
inline constexpr size_t kPosQuatPayload = 64;

inline constexpr size_t kParseErrorCount = 7;  // ParseError::None .. BadVersion
inline size_t index_of(ParseError e) { return static_cast<size_t>(e); }

constexpr size_t padded(size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }

// Big-endian loads from at least 4 / 8 readable bytes.
uint32_t load_u32(const uint8_t* p);
uint64_t load_u64(const uint8_t* p);
double load_f64(const uint8_t* p);

// The cookie we send, log mode '0'.
std::array<uint8_t, kCookieSize> make_cookie();
// None if `n >= 24` bytes at `p` are an acceptable cookie; BadVersion otherwise (Truncated if
// shorter). `version` receives the printable version text ("07.38") when given.
ParseError check_cookie(const uint8_t* p, size_t n, std::string* version = nullptr);

struct MessageHeader {
  uint32_t length = 0;  // 24 + payload, without padding
  uint32_t tv_sec = 0;
  uint32_t tv_usec = 0;
  int32_t sender = 0;
  int32_t type = 0;
  uint32_t sequence = 0;
  size_t payload_size() const { return length - kHeaderSize; }
  size_t wire_size() const { return kHeaderSize + padded(payload_size()); }
  uint64_t time_ns() const { return uint64_t{tv_sec} * 1'000'000'000u + uint64_t{tv_usec} * 1000u; }
};
// Truncated if n < 24; BadSize if the length field is out of [24, 24 + kMaxPayload].
ParseError parse_header(const uint8_t* p, size_t n, MessageHeader* out);

// The name in a sender/type description payload (see 3.).
ParseError decode_description(const uint8_t* payload, size_t n, std::string* name);

struct PosQuat {
  int32_t sensor = 0;
  std::array<double, 3> position{};
  std::array<double, 4> quat_xyzw{0.0, 0.0, 0.0, 1.0};
};
ParseError decode_pos_quat(const uint8_t* payload, size_t n, PosQuat* out);

// Encoding of what a client sends (cookie aside): one framed message, padding zeroed.
void append_message(std::vector<uint8_t>* out, int32_t type, int32_t sender, uint32_t tv_sec,
                    uint32_t tv_usec, uint32_t sequence, const uint8_t* payload, size_t n);
// A sender (kSenderDescription) or type (kTypeDescription) description of `id` named `name`.
void append_description(std::vector<uint8_t>* out, int32_t system_type, int32_t id, std::string_view name,
                        uint32_t tv_sec, uint32_t tv_usec, uint32_t sequence);

struct Event {
  enum class Kind {
    Cookie,      // the peer's cookie was accepted; name = its version ("07.38")
    SenderName,  // id = the peer's sender id, name = its name
    TypeName,    // id = the peer's type id, name = its name
    Pose,        // name = tracker (sender) name, pose, msg_time_ns
    Other,       // a well-formed message this decoder does not interpret; name = its type name
  };
  Kind kind = Kind::Other;
  int32_t id = 0;
  std::string name;
  PosQuat pose;
  uint64_t msg_time_ns = 0;  // the header's msg_time: the sender's clock, not ours
};

struct DecoderCounters {
  uint64_t bytes = 0;     // fed
  uint64_t messages = 0;  // complete framed messages (including rejected ones)
  uint64_t poses = 0;     // Pose events
  uint64_t other = 0;     // Other events
  std::array<uint64_t, kParseErrorCount> rejected{};
  uint64_t rejected_total() const;
};

// Decodes one direction of a VRPN TCP stream (cookie first, then messages) from chunks of any
// size. Holds at most one incomplete message (<= 24 + kMaxPayload bytes, allocated only once its
// header is validated). A bad cookie or a bad length breaks the stream for good: broken() is then
// true and further input is ignored until reset(). Other bad messages are skipped and counted.
class StreamDecoder {
 public:
  StreamDecoder() = default;
  void feed(const uint8_t* data, size_t n);
  // The next decoded event, oldest first; false if none is queued.
  bool next(Event* out);
  bool broken() const { return broken_ != ParseError::None; }
  ParseError broken_reason() const { return broken_; }
  bool cookie_received() const { return cookie_done_; }
  size_t pending_bytes() const { return partial_.size(); }  // an incomplete cookie/message
  const DecoderCounters& counters() const { return counters_; }
  // For a new connection: forgets state, ids and queued events; keeps the counters.
  void reset();

 private:
  void handle(const MessageHeader& h, const uint8_t* payload);
  void reject(ParseError e) { ++counters_.rejected[index_of(e)]; }
  void fail(ParseError e);

  bool cookie_done_ = false;
  ParseError broken_ = ParseError::None;
  std::vector<uint8_t> partial_;
  MessageHeader partial_header_;  // valid once partial_ holds >= kHeaderSize bytes of a message
  std::deque<Event> events_;
  std::unordered_map<int32_t, std::string> senders_;
  std::unordered_map<int32_t, std::string> types_;
  DecoderCounters counters_;
};

}  // namespace pf::mocap_source::vrpn
