// VRPN tracker client: golden bytes written by hand from the layout in vrpn_protocol.hpp (not with
// the emulator's or the client's encoder), the stream decoder fed in any chunking, the client
// against the emulator on 127.0.0.1 (faults, reconnects, server restart), and a seeded fuzz.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "mocap_emulator/vrpn_server.hpp"
#include "mocap_source/vrpn/vrpn_client.hpp"
#include "mocap_source/vrpn/vrpn_protocol.hpp"

namespace pf::mocap_source::vrpn {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<uint8_t>;

// ---- a tiny big-endian writer, for hand-built streams ----------------------------------------
struct Be {
  Bytes b;
  Be& u32(uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<uint8_t>(v >> s));
    return *this;
  }
  Be& i32(int32_t v) { return u32(static_cast<uint32_t>(v)); }
  Be& f64(double v) {
    uint64_t x = 0;
    std::memcpy(&x, &v, 8);
    u32(static_cast<uint32_t>(x >> 32));
    return u32(static_cast<uint32_t>(x));
  }
  Be& str(std::string_view s) {
    b.insert(b.end(), s.begin(), s.end());
    return *this;
  }
  Be& zero(size_t n) {
    b.insert(b.end(), n, 0);
    return *this;
  }
  Be& raw(const Bytes& x) {
    b.insert(b.end(), x.begin(), x.end());
    return *this;
  }
};

constexpr uint32_t kSec = 1700000000;
constexpr uint32_t kUsec = 250000;

Bytes hand_cookie(std::string_view version = "07.38", char log_mode = '0') {
  Be c;
  c.str("vrpn: ver. ").str(version).str("  ");
  c.b.push_back(static_cast<uint8_t>(log_mode));
  c.zero(5);
  return c.b;
}

// Header: length (24 + payload), tv_sec, tv_usec, sender, type, sequence; payload; zero padding.
Bytes hand_message(int32_t sender, int32_t type, const Bytes& payload, uint32_t seq = 0,
                   std::optional<uint32_t> length = std::nullopt) {
  Be m;
  m.u32(length.value_or(static_cast<uint32_t>(24 + payload.size()))).u32(kSec).u32(kUsec);
  m.i32(sender).i32(type).u32(seq).raw(payload);
  m.zero((8 - payload.size() % 8) % 8);
  return m.b;
}

Bytes hand_name(std::string_view name) {
  return Be{}.u32(static_cast<uint32_t>(name.size() + 1)).str(name).zero(1).b;
}
Bytes hand_sender(int32_t id, std::string_view name) { return hand_message(id, -1, hand_name(name)); }
Bytes hand_type(int32_t id, std::string_view name) { return hand_message(id, -2, hand_name(name)); }

Bytes hand_pos_quat(int32_t sensor, std::array<double, 3> p, std::array<double, 4> q_xyzw) {
  Be b;
  b.i32(sensor).i32(sensor);
  for (double v : p) b.f64(v);
  for (double v : q_xyzw) b.f64(v);
  return b.b;
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// Events rendered for comparison (doubles by bit pattern).
std::string render(const Event& e) {
  std::ostringstream s;
  s << static_cast<int>(e.kind) << '|' << e.id << '|' << e.name << '|' << e.msg_time_ns;
  if (e.kind == Event::Kind::Pose) {
    s << '|' << e.pose.sensor;
    for (double v : e.pose.position) s << '|' << std::hexfloat << v;
    for (double v : e.pose.quat_xyzw) s << '|' << std::hexfloat << v;
  }
  return s.str();
}

std::vector<std::string> drain(StreamDecoder& d) {
  std::vector<std::string> out;
  Event e;
  while (d.next(&e)) out.push_back(render(e));
  return out;
}

std::vector<Event> drain_events(StreamDecoder& d) {
  std::vector<Event> out;
  Event e;
  while (d.next(&e)) out.push_back(e);
  return out;
}

// The golden stream: cookie, sender 5 = "Drone1", type 3 = Pos_Quat, one report.
const std::array<double, 3> kPos{1.0, -2.5, 0.25};
const std::array<double, 4> kQuat{0.5, 0.5, 0.5, 0.5};

Bytes golden_stream() {
  return cat({hand_cookie(), hand_sender(5, "Drone1"), hand_type(3, "vrpn_Tracker Pos_Quat"),
              hand_message(5, 3, hand_pos_quat(0, kPos, kQuat), 7)});
}

// ---- golden bytes ------------------------------------------------------------------------------

TEST(VrpnGolden, CookieBytes) {
  const Bytes expected = {'v', 'r', 'p', 'n', ':', ' ', 'v', 'e', 'r', '.', ' ', '0',
                          '7', '.', '3', '8', ' ', ' ', '0', 0,   0,   0,   0,   0};
  EXPECT_EQ(hand_cookie(), expected);
  const auto ours = make_cookie();
  EXPECT_EQ(Bytes(ours.begin(), ours.end()), expected);

  std::string version;
  EXPECT_EQ(check_cookie(expected.data(), expected.size(), &version), ParseError::None);
  EXPECT_EQ(version, "07.38");
  const Bytes other_minor = hand_cookie("07.35", '3');
  EXPECT_EQ(check_cookie(other_minor.data(), other_minor.size()), ParseError::None);
  for (const Bytes& bad : {hand_cookie("08.00"), hand_cookie("06.99"), hand_cookie("07.38", 'x'),
                           hand_cookie("07.38", '4'), Bytes(24, 'A')})
    EXPECT_EQ(check_cookie(bad.data(), bad.size()), ParseError::BadVersion);
  EXPECT_EQ(check_cookie(expected.data(), 23), ParseError::Truncated);
}

TEST(VrpnGolden, PosQuatMessageBytes) {
  // Literal bytes of the layout: length 88, time 1700000000 s 250000 us, sender 5, type 3, seq 7,
  // sensor 0, padding, x y z = 1, -2.5, 0.25, quaternion x y z w = 0.5 each.
  const Bytes literal = {
      0x00, 0x00, 0x00, 0x58, 0x65, 0x53, 0xF1, 0x00, 0x00, 0x03, 0xD0, 0x90,  // length, sec, usec
      0x00, 0x00, 0x00, 0x05, 0x00, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00, 0x07,  // sender, type, seq
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,                          // sensor, padding
      0x3F, 0xF0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,                          // 1.0
      0xC0, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,                          // -2.5
      0x3F, 0xD0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,                          // 0.25
      0x3F, 0xE0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,                          // 0.5 (x)
      0x3F, 0xE0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,                          // 0.5 (y)
      0x3F, 0xE0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,                          // 0.5 (z)
      0x3F, 0xE0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,                          // 0.5 (w)
  };
  EXPECT_EQ(hand_message(5, 3, hand_pos_quat(0, kPos, kQuat), 7), literal);

  MessageHeader h;
  ASSERT_EQ(parse_header(literal.data(), literal.size(), &h), ParseError::None);
  EXPECT_EQ(h.length, 88u);
  EXPECT_EQ(h.sender, 5);
  EXPECT_EQ(h.type, 3);
  EXPECT_EQ(h.sequence, 7u);
  EXPECT_EQ(h.wire_size(), literal.size());
  EXPECT_EQ(h.time_ns(), uint64_t{kSec} * 1'000'000'000u + uint64_t{kUsec} * 1000u);
  PosQuat pq;
  ASSERT_EQ(decode_pos_quat(literal.data() + 24, 64, &pq), ParseError::None);
  EXPECT_EQ(pq.sensor, 0);
  EXPECT_EQ(pq.position, kPos);
  EXPECT_EQ(pq.quat_xyzw, kQuat);
}

TEST(VrpnGolden, SenderDescriptionBytes) {
  // length 24 + 4 + 7 = 35, sender field = the id described (5), type -1, payload n = 7,
  // "Drone1\0", 5 bytes of padding to 16.
  const Bytes literal = {
      0x00, 0x00, 0x00, 0x23, 0x65, 0x53, 0xF1, 0x00, 0x00, 0x03, 0xD0, 0x90, 0x00, 0x00,
      0x00, 0x05, 0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x07,
      'D',  'r',  'o',  'n',  'e',  '1',  0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
  };
  EXPECT_EQ(hand_sender(5, "Drone1"), literal);
  // The client's own encoder writes the same bytes.
  Bytes ours;
  append_description(&ours, kSenderDescription, 5, "Drone1", kSec, kUsec, 0);
  EXPECT_EQ(ours, literal);
  std::string name;
  EXPECT_EQ(decode_description(literal.data() + 24, 11, &name), ParseError::None);
  EXPECT_EQ(name, "Drone1");
}

TEST(VrpnGolden, StreamDecodesToTrackerAndPose) {
  const Bytes stream = golden_stream();
  StreamDecoder d;
  d.feed(stream.data(), stream.size());
  const auto events = drain_events(d);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].kind, Event::Kind::Cookie);
  EXPECT_EQ(events[0].name, "07.38");
  EXPECT_EQ(events[1].kind, Event::Kind::SenderName);
  EXPECT_EQ(events[1].id, 5);
  EXPECT_EQ(events[1].name, "Drone1");
  EXPECT_EQ(events[2].kind, Event::Kind::TypeName);
  EXPECT_EQ(events[2].id, 3);
  EXPECT_EQ(events[2].name, "vrpn_Tracker Pos_Quat");
  ASSERT_EQ(events[3].kind, Event::Kind::Pose);
  EXPECT_EQ(events[3].name, "Drone1");
  EXPECT_EQ(events[3].pose.sensor, 0);
  EXPECT_EQ(events[3].pose.position, kPos);
  EXPECT_EQ(events[3].pose.quat_xyzw, kQuat);
  EXPECT_EQ(events[3].msg_time_ns, uint64_t{kSec} * 1'000'000'000u + uint64_t{kUsec} * 1000u);
  EXPECT_EQ(d.counters().messages, 3u);
  EXPECT_EQ(d.counters().poses, 1u);
  EXPECT_EQ(d.counters().rejected_total(), 0u);
  EXPECT_EQ(d.pending_bytes(), 0u);
  EXPECT_FALSE(d.broken());
}

TEST(VrpnGolden, OneByteAtATimeGivesTheSameEvents) {
  const Bytes stream = golden_stream();
  StreamDecoder whole;
  whole.feed(stream.data(), stream.size());
  const auto expected = drain(whole);
  StreamDecoder bytewise;
  std::vector<std::string> got;
  for (uint8_t byte : stream) {
    bytewise.feed(&byte, 1);
    for (auto& e : drain(bytewise)) got.push_back(std::move(e));
  }
  EXPECT_EQ(got, expected);
  EXPECT_EQ(bytewise.counters().messages, whole.counters().messages);
  EXPECT_EQ(bytewise.pending_bytes(), 0u);
}

// ---- decoder rejections ------------------------------------------------------------------------

struct Decoded {
  std::vector<Event> events;
  DecoderCounters counters;
  ParseError broken = ParseError::None;
};

Decoded decode(const Bytes& stream) {
  StreamDecoder d;
  d.feed(stream.data(), stream.size());
  return {drain_events(d), d.counters(), d.broken_reason()};
}

Bytes described() {
  return cat({hand_cookie(), hand_sender(5, "Drone1"), hand_type(3, "vrpn_Tracker Pos_Quat")});
}
Bytes good_pose() { return hand_message(5, 3, hand_pos_quat(0, kPos, kQuat)); }

size_t poses_in(const Decoded& r) {
  size_t n = 0;
  for (const auto& e : r.events) n += e.kind == Event::Kind::Pose ? 1 : 0;
  return n;
}

TEST(VrpnDecoder, SkippableRejectionsAreCountedAndTheStreamGoesOn) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Bytes short_payload = hand_pos_quat(0, kPos, kQuat);
  short_payload.resize(40);
  Bytes long_payload = hand_pos_quat(0, kPos, kQuat);
  long_payload.resize(72, 0);
  struct Case {
    const char* what;
    Bytes message;
    ParseError expected;
  };
  const std::vector<Case> cases = {
      {"payload 40", hand_message(5, 3, short_payload), ParseError::Truncated},
      {"payload 72", hand_message(5, 3, long_payload), ParseError::BadSize},
      {"NaN x", hand_message(5, 3, hand_pos_quat(0, {nan, 0, 0}, kQuat)), ParseError::NotFinite},
      {"inf w", hand_message(5, 3, hand_pos_quat(0, kPos, {0, 0, 0, inf})), ParseError::NotFinite},
      {"undescribed type", hand_message(5, 9, hand_pos_quat(0, kPos, kQuat)), ParseError::UnknownMessage},
      {"undescribed sender", hand_message(6, 3, hand_pos_quat(0, kPos, kQuat)), ParseError::UnknownMessage},
      {"system type -7", hand_message(0, -7, {}), ParseError::UnknownMessage},
      {"description < 4", hand_message(1, -1, {0, 0}), ParseError::Truncated},
      {"description > 100", hand_sender(1, std::string(97, 'a')), ParseError::BadSize},
      {"name count 0", hand_message(1, -1, Be{}.u32(0).str("ab").b), ParseError::BadSize},
      {"name count > payload", hand_message(1, -1, Be{}.u32(50).str("ab").b), ParseError::HugeCount},
      {"empty name", hand_message(1, -1, Be{}.u32(1).zero(1).b), ParseError::BadSize},
      {"id 5000", hand_sender(5000, "x"), ParseError::HugeCount},
      {"id -3 described", hand_type(-3, "x"), ParseError::HugeCount},
  };
  for (const auto& c : cases) {
    const Decoded r = decode(cat({described(), c.message, good_pose()}));
    EXPECT_EQ(r.counters.rejected[index_of(c.expected)], 1u) << c.what;
    EXPECT_EQ(r.counters.rejected_total(), 1u) << c.what;
    EXPECT_EQ(r.broken, ParseError::None) << c.what;
    EXPECT_EQ(poses_in(r), 1u) << c.what;  // the good report after it still decodes
  }
  // A 96-character name (payload exactly 100) is still fine.
  const Decoded ok = decode(cat({described(), hand_sender(1, std::string(95, 'a'))}));
  EXPECT_EQ(ok.counters.rejected_total(), 0u);
}

TEST(VrpnDecoder, WellFormedMessagesOfOtherTypesAreNotRejections) {
  const Decoded r =
      decode(cat({described(), hand_type(4, "vrpn_Tracker Velocity"), hand_message(5, 4, Bytes(72, 0)),
                  hand_message(0, -4, Bytes(12, 0)), good_pose()}));
  EXPECT_EQ(r.counters.rejected_total(), 0u);
  EXPECT_EQ(r.counters.other, 2u);
  EXPECT_EQ(poses_in(r), 1u);
}

TEST(VrpnDecoder, BadLengthsBreakTheStreamWithoutAllocating) {
  for (uint32_t length : {0u, 23u, 24u + 64001u, 0x7ffffff0u, 0xffffffffu}) {
    StreamDecoder d;
    const Bytes head = cat({described(), hand_message(5, 3, {}, 0, length)});
    d.feed(head.data(), head.size());
    EXPECT_TRUE(d.broken()) << length;
    EXPECT_EQ(d.broken_reason(), ParseError::BadSize) << length;
    EXPECT_EQ(d.counters().rejected[index_of(ParseError::BadSize)], 1u);
    EXPECT_EQ(d.pending_bytes(), 0u);
    const Bytes more = good_pose();
    d.feed(more.data(), more.size());  // ignored once broken
    EXPECT_EQ(d.counters().poses, 0u);
    d.reset();  // a new connection starts over
    const Bytes again = cat({described(), good_pose()});
    d.feed(again.data(), again.size());
    EXPECT_EQ(d.counters().poses, 1u);
  }
  // The largest legal message is held while incomplete, and no more.
  StreamDecoder d;
  const Bytes head = cat({described(), hand_message(5, 77, {}, 0, 24 + 64000)});
  d.feed(head.data(), head.size());
  EXPECT_FALSE(d.broken());
  EXPECT_EQ(d.pending_bytes(), 24u);
  const Bytes body(64000, 0);
  d.feed(body.data(), body.size() - 1);
  EXPECT_EQ(d.pending_bytes(), 24u + 63999u);
  d.feed(body.data(), 1);
  EXPECT_EQ(d.pending_bytes(), 0u);
  EXPECT_EQ(d.counters().rejected[index_of(ParseError::UnknownMessage)], 1u);
}

TEST(VrpnDecoder, BadCookieBreaksTheStream) {
  const Decoded r = decode(cat({hand_cookie("08.00"), hand_sender(5, "Drone1")}));
  EXPECT_EQ(r.broken, ParseError::BadVersion);
  EXPECT_EQ(r.counters.rejected[index_of(ParseError::BadVersion)], 1u);
  EXPECT_TRUE(r.events.empty());
}

// ---- client against the emulator on 127.0.0.1 ---------------------------------------------------

class ServerThread {
 public:
  explicit ServerThread(ServerConfig config) : server(std::move(config)) {}
  ~ServerThread() { stop(); }
  bool start() {
    std::string why;
    if (!server.start(&why)) {
      ADD_FAILURE() << why;
      return false;
    }
    running_ = true;
    thread_ = std::thread([this] {
      while (running_) server.service(5ms);
    });
    return true;
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
    server.stop();
  }
  VrpnServer server;

 private:
  std::atomic<bool> running_{false};
  std::thread thread_;
};

ServerConfig server_config(uint16_t port = 0, std::string version = "07.38") {
  ServerConfig c;
  c.address = "127.0.0.1";
  c.port = port;
  c.trackers = {"Drone1", "Drone2"};
  c.cookie_version = std::move(version);
  return c;
}

ClientConfig client_config(uint16_t port, double reconnect_period_s = 0.2) {
  ClientConfig c;
  c.host = "127.0.0.1";
  c.port = port;
  c.trackers = {"Drone1", "Drone2"};
  c.reconnect_period_s = reconnect_period_s;
  return c;
}

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return done();
}

const RigidBody* find_body(const Frame& f, const std::string& name) {
  for (const auto& b : f.bodies)
    if (b.name == name) return &b;
  return nullptr;
}

// Sends a pose of `tracker` every 20 ms until the client delivers a frame holding it.
std::optional<RigidBody> send_until_received(VrpnServer& server, VrpnClient& client,
                                             const std::string& tracker, const Eigen::Vector3d& p,
                                             std::chrono::milliseconds timeout = 3s) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    server.send_pose(tracker, p, Eigen::Quaterniond::Identity());
    const auto poll_end = std::chrono::steady_clock::now() + 20ms;
    while (std::chrono::steady_clock::now() < poll_end) {
      if (auto f = client.poll(5ms))
        if (const RigidBody* b = find_body(*f, tracker); b && b->position == p) return *b;
    }
  }
  return std::nullopt;
}

uint64_t realtime_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000u + static_cast<uint64_t>(ts.tv_nsec);
}

TEST(VrpnRoundTrip, TwoTrackersArriveWithTheirNames) {
  ServerThread st(server_config());
  ASSERT_TRUE(st.start());
  ASSERT_NE(st.server.port(), 0);
  VrpnClient client(client_config(st.server.port()));
  std::string why;
  ASSERT_TRUE(client.connect(&why)) << why;
  EXPECT_TRUE(client.connected());
  ASSERT_TRUE(wait_until([&] { return st.server.clients() == 1; }, 2s));

  const Eigen::Vector3d p1(1.25, -0.5, 2.0), p2(-3.0, 4.5, 0.125);
  const Eigen::Quaterniond q1(0.9, 0.1, -0.3, 0.2), q2(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  const uint64_t before = realtime_now_ns();
  ASSERT_TRUE(st.server.send_pose("Drone1", p1, q1));
  ASSERT_TRUE(st.server.send_pose("Drone2", p2, q2));
  EXPECT_FALSE(st.server.send_pose("Nobody", p2, q2));

  std::map<std::string, RigidBody> seen;
  std::vector<uint64_t> numbers;
  const auto end = std::chrono::steady_clock::now() + 3s;
  while (seen.size() < 2 && std::chrono::steady_clock::now() < end) {
    if (auto f = client.poll(50ms)) {
      numbers.push_back(f->frame_number);
      EXPECT_GE(f->received_ns, before);
      EXPECT_LE(f->received_ns, realtime_now_ns());
      EXPECT_EQ(f->capture_ns, f->received_ns);
      EXPECT_FALSE(f->latency_s.has_value());
      for (const auto& b : f->bodies) seen[b.name] = b;
    }
  }
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen["Drone1"].position, p1);
  EXPECT_EQ(seen["Drone1"].orientation.coeffs(), q1.coeffs());  // sent as is, exactly
  EXPECT_EQ(seen["Drone1"].id, 0);
  EXPECT_TRUE(seen["Drone1"].tracked);
  EXPECT_EQ(seen["Drone2"].position, p2);
  EXPECT_EQ(seen["Drone2"].orientation.coeffs(), q2.coeffs());
  ASSERT_FALSE(numbers.empty());
  EXPECT_EQ(numbers.front(), 1u);
  for (size_t i = 1; i < numbers.size(); ++i) EXPECT_EQ(numbers[i], numbers[i - 1] + 1);

  const Counters c = client.counters();
  EXPECT_EQ(c.poses, 2u);
  EXPECT_EQ(c.rejected_total(), 0u);
  EXPECT_EQ(c.connects, 1u);
  EXPECT_EQ(c.reconnects, 0u);
  EXPECT_GE(c.messages, 2u + 2u + 3u);  // descriptions (senders, types) and the reports

  // The client described itself as a VRPN tracker client does.
  ASSERT_TRUE(wait_until([&] { return st.server.stats().client_types.size() >= 18; }, 2s));
  const auto stats = st.server.stats();
  const std::set<std::string> senders(stats.client_senders.begin(), stats.client_senders.end());
  EXPECT_TRUE(senders.count("VRPN Control"));
  EXPECT_TRUE(senders.count("Drone1"));
  EXPECT_TRUE(senders.count("Drone2"));
  const std::set<std::string> types(stats.client_types.begin(), stats.client_types.end());
  EXPECT_TRUE(types.count("vrpn_Tracker Pos_Quat"));
  EXPECT_EQ(stats.handshakes, 1u);
}

TEST(VrpnRoundTrip, OnlyConfiguredTrackersAndAbsentWhenSilent) {
  ServerThread st(server_config());
  ASSERT_TRUE(st.start());
  ClientConfig cc = client_config(st.server.port());
  cc.trackers = {"Drone1@localhost"};  // the "@host" part is ignored
  VrpnClient client(cc);
  // No connect(): poll connects by itself.
  ASSERT_TRUE(send_until_received(st.server, client, "Drone1", {1, 2, 3}));
  st.server.send_pose("Drone2", {4, 5, 6}, Eigen::Quaterniond::Identity());
  st.server.send_pose("Drone1", {7, 8, 9}, Eigen::Quaterniond::Identity(), /*sensor=*/1);
  const auto f = send_until_received(st.server, client, "Drone1", {0, 0, 1});
  ASSERT_TRUE(f);
  EXPECT_GE(client.counters().ignored, 2u);  // Drone2, and sensor 1

  // With both configured, a tracker that falls silent is absent from later frames.
  VrpnClient both(client_config(st.server.port()));
  ASSERT_TRUE(send_until_received(st.server, both, "Drone1", {1, 1, 1}));
  st.server.send_pose("Drone2", {2, 2, 2}, Eigen::Quaterniond::Identity());
  ASSERT_TRUE(wait_until(
      [&] {
        auto fr = both.poll(10ms);
        return fr && find_body(*fr, "Drone2");
      },
      2s));
  for (int i = 0; i < 5; ++i) {
    const auto only1 = send_until_received(st.server, both, "Drone1", {double(i), 0, 0});
    ASSERT_TRUE(only1);
  }
  st.server.send_pose("Drone1", {9, 9, 9}, Eigen::Quaterniond::Identity());
  std::optional<Frame> fr;
  ASSERT_TRUE(wait_until([&] { return (fr = both.poll(10ms)).has_value(); }, 2s));
  EXPECT_EQ(fr->bodies.size(), 1u);
  EXPECT_EQ(find_body(*fr, "Drone2"), nullptr);
}

TEST(VrpnRoundTrip, InjectedFaultsAreRejectedAndCounted) {
  ServerThread st(server_config());
  ASSERT_TRUE(st.start());
  VrpnClient client(client_config(st.server.port()));
  std::string why;
  ASSERT_TRUE(client.connect(&why)) << why;
  ASSERT_TRUE(send_until_received(st.server, client, "Drone1", {0, 0, 0}));

  struct Case {
    Fault fault;
    ParseError expected;
  };
  double x = 1.0;
  for (const Case& c :
       {Case{Fault::Truncated, ParseError::Truncated}, Case{Fault::NaN, ParseError::NotFinite},
        Case{Fault::UnknownType, ParseError::UnknownMessage}}) {
    const uint64_t before = client.counters().rejected_of(c.expected);
    st.server.inject(c.fault);
    st.server.send_pose("Drone1", {-1, -1, -1}, Eigen::Quaterniond::Identity());
    ASSERT_TRUE(send_until_received(st.server, client, "Drone1", {x, 0, 0}));
    x += 1.0;
    EXPECT_EQ(client.counters().rejected_of(c.expected), before + 1) << static_cast<int>(c.fault);
    EXPECT_TRUE(client.connected());
  }
  Counters c = client.counters();
  EXPECT_EQ(c.rejected_total(), 3u);
  EXPECT_EQ(c.connection_lost, 0u);
  EXPECT_EQ(c.connects, 1u);

  // BadLength: the stream cannot be resynchronized, so the connection is dropped and re-made
  // within the reconnect period.
  const double period = client.config().reconnect_period_s;
  st.server.inject(Fault::BadLength);
  st.server.send_pose("Drone1", {-1, -1, -1}, Eigen::Quaterniond::Identity());
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(wait_until(
      [&] {
        client.poll(5ms);
        return client.counters().connection_lost == 1;
      },
      2s));
  ASSERT_TRUE(wait_until(
      [&] {
        client.poll(5ms);
        return client.connected();
      },
      3s));
  const double reconnect_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(reconnect_s, period) << "re-established after " << reconnect_s << " s";
  c = client.counters();
  EXPECT_EQ(c.rejected_of(ParseError::BadSize), 1u);
  EXPECT_EQ(c.reconnects, 1u);
  EXPECT_EQ(c.connects, 2u);
  ASSERT_TRUE(send_until_received(st.server, client, "Drone1", {42, 0, 0}));
  EXPECT_EQ(st.server.stats().faults_sent, 4u);
  std::printf("[ measured ] BadLength -> reconnected in %.3f s (reconnect_period_s %.2f)\n", reconnect_s,
              period);
}

TEST(VrpnRoundTrip, ServerRestartIsFollowedByAReconnect) {
  auto first = std::make_unique<ServerThread>(server_config());
  ASSERT_TRUE(first->start());
  const uint16_t port = first->server.port();
  VrpnClient client(client_config(port, 0.1));
  std::string why;
  ASSERT_TRUE(client.connect(&why)) << why;
  ASSERT_TRUE(send_until_received(first->server, client, "Drone2", {1, 0, 0}));

  first.reset();  // server gone
  ASSERT_TRUE(wait_until(
      [&] {
        client.poll(5ms);
        return !client.connected();
      },
      2s));
  EXPECT_EQ(client.counters().connection_lost, 1u);
  // While it is down, attempts fail (about one per reconnect period).
  const auto down_until = std::chrono::steady_clock::now() + 350ms;
  while (std::chrono::steady_clock::now() < down_until) EXPECT_FALSE(client.poll(10ms).has_value());
  EXPECT_GE(client.counters().connect_failures, 1u);
  EXPECT_LE(client.counters().connect_failures, 8u);
  EXPECT_FALSE(client.last_error().empty());

  ServerThread second(server_config(port));
  ASSERT_TRUE(second.start());
  ASSERT_TRUE(send_until_received(second.server, client, "Drone2", {2, 0, 0}));
  EXPECT_TRUE(client.connected());
  EXPECT_EQ(client.counters().reconnects, 1u);
  EXPECT_EQ(client.counters().rejected_total(), 0u);
}

TEST(VrpnRoundTrip, OtherMajorVersionIsRefused) {
  ServerThread st(server_config(0, "08.00"));
  ASSERT_TRUE(st.start());
  VrpnClient client(client_config(st.server.port()));
  std::string why;
  EXPECT_FALSE(client.connect(&why));
  EXPECT_NE(why.find("bad version"), std::string::npos) << why;
  EXPECT_FALSE(client.connected());
  EXPECT_EQ(client.counters().rejected_of(ParseError::BadVersion), 1u);
  EXPECT_EQ(client.counters().connect_failures, 1u);
}

TEST(VrpnRoundTrip, NobodyListening) {
  // An ephemeral port that was just free (bound and closed again).
  uint16_t port = 0;
  {
    VrpnServer s(server_config());
    ASSERT_TRUE(s.start(nullptr));
    port = s.port();
  }
  VrpnClient client(client_config(port));
  std::string why;
  EXPECT_FALSE(client.connect(&why));
  EXPECT_FALSE(why.empty());
  EXPECT_FALSE(client.poll(0ms).has_value());
}

// ---- fuzz --------------------------------------------------------------------------------------

Bytes fuzz_base() {
  Bytes s =
      cat({hand_cookie(), hand_sender(0, "VRPN Control"), hand_sender(1, "Drone1"), hand_sender(2, "Drone2"),
           hand_type(4, "vrpn_Tracker Pos_Quat"), hand_type(5, "vrpn_Tracker Velocity")});
  for (int i = 0; i < 6; ++i) {
    const double v = 0.5 * i - 1.0;
    s = cat({s, hand_message(1 + i % 2, 4, hand_pos_quat(0, {v, 1.0, -v}, {0, 0, 0.6, 0.8}), 10 + i)});
  }
  return cat({s, hand_message(1, 5, Bytes(72, 0)), hand_message(0, -4, Bytes(9, 1))});
}

Bytes mutate(const Bytes& base, std::mt19937_64& rng) {
  Bytes s = base;
  auto pick = [&](size_t n) { return n == 0 ? size_t{0} : static_cast<size_t>(rng() % n); };
  const unsigned kind = static_cast<unsigned>(rng() % 8);
  switch (kind) {
    case 0:  // truncation
      s.resize(pick(s.size() + 1));
      break;
    case 1: {  // bit flips
      const size_t flips = 1 + pick(8);
      for (size_t i = 0; i < flips; ++i) s[pick(s.size())] ^= static_cast<uint8_t>(1u << pick(8));
      break;
    }
    case 2: {  // a length field (or any word at a multiple of 8 past the cookie) made huge/odd
      const uint32_t values[] = {0u,          23u,          24u,
                                 25u,         24u + 64000u, 24u + 64001u,
                                 0x7fffffffu, 0xffffffffu,  static_cast<uint32_t>(rng())};
      const size_t at = 24 + 8 * pick((s.size() - 24) / 8);
      const uint32_t v = values[pick(std::size(values))];
      for (int k = 0; k < 4 && at + k < s.size(); ++k) s[at + k] = static_cast<uint8_t>(v >> (24 - 8 * k));
      break;
    }
    case 3: {  // insert or delete a run of bytes
      const size_t at = pick(s.size() + 1), n = 1 + pick(16);
      if (rng() & 1) {
        Bytes junk(n);
        for (auto& b : junk) b = static_cast<uint8_t>(rng());
        s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), junk.begin(), junk.end());
      } else {
        s.erase(s.begin() + static_cast<std::ptrdiff_t>(at),
                s.begin() + static_cast<std::ptrdiff_t>(std::min(s.size(), at + n)));
      }
      break;
    }
    case 4: {  // random bytes of a random size, sometimes after a valid cookie
      Bytes r(pick(600));
      for (auto& b : r) b = static_cast<uint8_t>(rng());
      s = (rng() & 1) ? cat({hand_cookie(), r}) : r;
      break;
    }
    case 5: {  // a NaN/inf written over an 8-byte slot
      const uint64_t bits = (rng() & 1) ? 0x7ff8000000000000ull : 0xfff0000000000000ull;
      const size_t at = 24 + 8 * pick((s.size() - 24) / 8);
      for (int k = 0; k < 8 && at + k < s.size(); ++k) s[at + k] = static_cast<uint8_t>(bits >> (56 - 8 * k));
      break;
    }
    case 6: {  // a splice of the stream onto itself (duplicated / reordered messages)
      const size_t a = pick(s.size()), b = pick(s.size());
      const Bytes piece(s.begin() + static_cast<std::ptrdiff_t>(std::min(a, b)),
                        s.begin() + static_cast<std::ptrdiff_t>(std::max(a, b)));
      s.insert(s.begin() + static_cast<std::ptrdiff_t>(pick(s.size() + 1)), piece.begin(), piece.end());
      break;
    }
    default: {  // a description with a random name length / count field
      Be d;
      d.u32(static_cast<uint32_t>(rng() % 200)).zero(pick(120));
      s = cat({s, hand_message(static_cast<int32_t>(rng() % 4000) - 1000, (rng() & 1) ? -1 : -2, d.b)});
      break;
    }
  }
  return s;
}

TEST(VrpnFuzz, MutatedStreamsNeverCrashHangOrDependOnChunking) {
  std::mt19937_64 rng(0x5652504eull);  // "VRPN"
  const Bytes base = fuzz_base();
  constexpr int kStreams = 100000;
  std::array<uint64_t, kParseErrorCount> rejected{};
  uint64_t broken = 0, poses = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kStreams; ++i) {
    const Bytes s = mutate(base, rng);
    // Whole.
    StreamDecoder whole;
    whole.feed(s.data(), s.size());
    const auto expected = drain(whole);
    // Random chunks, each copied into its own exact-size buffer (so ASan sees any overread).
    StreamDecoder chunked;
    std::vector<std::string> got;
    for (size_t at = 0; at < s.size();) {
      const size_t n = std::min(s.size() - at, size_t{1} + static_cast<size_t>(rng() % 97));
      const Bytes chunk(s.begin() + static_cast<std::ptrdiff_t>(at),
                        s.begin() + static_cast<std::ptrdiff_t>(at + n));
      chunked.feed(chunk.data(), chunk.size());
      for (auto& e : drain(chunked)) got.push_back(std::move(e));
      at += n;
      ASSERT_LE(chunked.pending_bytes(), kHeaderSize + kMaxPayload);
    }
    ASSERT_EQ(got, expected) << "stream " << i;
    ASSERT_EQ(chunked.counters().rejected, whole.counters().rejected) << "stream " << i;
    ASSERT_EQ(chunked.counters().messages, whole.counters().messages) << "stream " << i;
    ASSERT_EQ(chunked.broken_reason(), whole.broken_reason()) << "stream " << i;
    for (size_t k = 0; k < kParseErrorCount; ++k) rejected[k] += whole.counters().rejected[k];
    broken += whole.broken() ? 1 : 0;
    poses += whole.counters().poses;
  }
  // And the single-message decoders on random sizes and bytes.
  for (int i = 0; i < kStreams; ++i) {
    Bytes b(static_cast<size_t>(rng() % 130));
    for (auto& x : b) x = static_cast<uint8_t>(rng());
    if (b.size() >= 4 && (rng() & 1)) b[0] = b[1] = 0, b[2] = 0, b[3] = static_cast<uint8_t>(rng() % 130);
    std::string name;
    PosQuat pq;
    MessageHeader h;
    const ParseError e1 = decode_description(b.data(), b.size(), &name);
    const ParseError e2 = decode_pos_quat(b.data(), b.size(), &pq);
    parse_header(b.data(), b.size(), &h);
    check_cookie(b.data(), b.size());
    if (e1 == ParseError::None) {
      ASSERT_FALSE(name.empty());
    }
    if (e2 == ParseError::None) {
      for (double v : pq.position) ASSERT_TRUE(std::isfinite(v));
      for (double v : pq.quat_xyzw) ASSERT_TRUE(std::isfinite(v));
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ measured ] %d streams + %d messages in %.2f s; broken %llu, poses %llu, rejected:", kStreams,
              kStreams, seconds, static_cast<unsigned long long>(broken),
              static_cast<unsigned long long>(poses));
  for (size_t k = 1; k < kParseErrorCount; ++k)
    std::printf(" %s=%llu", to_string(static_cast<ParseError>(k)),
                static_cast<unsigned long long>(rejected[k]));
  std::printf("\n");
  for (size_t k = 1; k < kParseErrorCount; ++k)
    EXPECT_GT(rejected[k], 0u) << to_string(static_cast<ParseError>(k));
  EXPECT_GT(broken, 0u);
  EXPECT_GT(poses, 0u);
}

TEST(VrpnFuzz, ClientSurvivesMutatedMessagesOverTcp) {
  ServerThread st(server_config());
  ASSERT_TRUE(st.start());
  VrpnClient client(client_config(st.server.port(), 0.05));
  std::string why;
  ASSERT_TRUE(client.connect(&why)) << why;
  ASSERT_TRUE(send_until_received(st.server, client, "Drone1", {0, 0, 0}));
  // The emulator's ids: sender 1 = Drone1, type 4 = Pos_Quat (its registration order).
  std::mt19937_64 rng(7);
  const Bytes good = hand_message(1, 4, hand_pos_quat(0, {0.5, 0.5, 0.5}, {0, 0, 0, 1}));
  for (int round = 0; round < 40; ++round) {
    Bytes burst;
    for (int i = 0; i < 50; ++i) {
      Bytes m = good;
      const size_t flips = 1 + rng() % 4;
      // Flip bits anywhere but in the length field (framing intact: rejected or accepted, never lost).
      for (size_t k = 0; k < flips; ++k)
        m[4 + rng() % (m.size() - 4)] ^= static_cast<uint8_t>(1u << (rng() % 8));
      burst.insert(burst.end(), m.begin(), m.end());
    }
    st.server.send_raw(burst);
    ASSERT_TRUE(send_until_received(st.server, client, "Drone1", {double(round), 1, 1})) << round;
  }
  Counters c = client.counters();
  EXPECT_EQ(c.connection_lost, 0u);
  EXPECT_GT(c.rejected_total(), 0u);
  EXPECT_GE(c.messages, 40u * 50u);

  // Now with corrupt lengths: every such burst costs the connection, which comes back.
  for (int round = 0; round < 5; ++round) {
    Bytes bad = good;
    bad[0] = 0xff;
    st.server.send_raw(cat({good, bad, good}));
    ASSERT_TRUE(wait_until(
        [&] {
          client.poll(5ms);
          return client.counters().connection_lost == static_cast<uint64_t>(round + 1);
        },
        2s))
        << round;
    ASSERT_TRUE(send_until_received(st.server, client, "Drone1", {double(round), 2, 2})) << round;
  }
  c = client.counters();
  EXPECT_EQ(c.reconnects, 5u);
  EXPECT_EQ(c.rejected_of(ParseError::BadSize), 5u);
}

}  // namespace
}  // namespace pf::mocap_source::vrpn
