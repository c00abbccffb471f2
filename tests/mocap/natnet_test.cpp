// NatNet: golden packets built here by hand from shared/protocols/NATNET.md (not by the emulator),
// the emulator <-> client round trip on 127.0.0.1 (ephemeral ports, unicast only), and a seeded fuzz
// of the parser and of the client's accounting.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string_view>
#include <thread>

#include "mocap_emulator/natnet_server.hpp"
#include "mocap_source/natnet/natnet_client.hpp"
#include "mocap_source/natnet/natnet_parser.hpp"

namespace pf::mocap_source::natnet {
namespace {

using namespace std::chrono_literals;

struct Version {
  uint8_t major, minor;
};
std::string version_name(const testing::TestParamInfo<Version>& i) {
  return "v" + std::to_string(i.param.major) + "_" + std::to_string(i.param.minor);
}
bool counted(Version v) { return v.major == 4 && v.minor >= 1; }  // 4.1: byte counts

// ---- a tiny little-endian byte writer (the third, independent spelling of the layout) ----

class W {
 public:
  explicit W(uint16_t id) {
    u16(id);
    u16(0);
  }
  void u8(uint8_t v) { b_.push_back(v); }
  void u16(uint16_t v) { le(v, 2); }
  void i16(int16_t v) { le(static_cast<uint16_t>(v), 2); }
  void u32(uint32_t v) { le(v, 4); }
  void i32(int32_t v) { le(static_cast<uint32_t>(v), 4); }
  void u64(uint64_t v) { le(v, 8); }
  void f32(float v) { le(std::bit_cast<uint32_t>(v), 4); }
  void f64(double v) { le(std::bit_cast<uint64_t>(v), 8); }
  void f3(float a, float b, float c) {
    f32(a);
    f32(b);
    f32(c);
  }
  void str(std::string_view s) {
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  void count(int32_t n) {  // a count field: remembered for the fuzz
    counts_.push_back(b_.size());
    i32(n);
  }
  size_t hole() {
    const size_t at = b_.size();
    i32(0);
    return at;
  }
  void fill_length(size_t at, int32_t delta = 0) {
    set32(at, static_cast<uint32_t>(static_cast<int32_t>(b_.size() - at - 4) + delta));
  }
  void set32(size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b_[at + i] = static_cast<uint8_t>(v >> (8 * i));
  }
  std::vector<uint8_t> packet() const {
    std::vector<uint8_t> p = b_;
    const size_t n = p.size() - 4;
    p[2] = static_cast<uint8_t>(n);
    p[3] = static_cast<uint8_t>(n >> 8);
    return p;
  }
  const std::vector<size_t>& counts() const { return counts_; }

 private:
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t> b_;
  std::vector<size_t> counts_;
};

struct Golden {
  std::vector<uint8_t> bytes;
  std::vector<size_t> count_offsets;
};

std::vector<uint8_t> golden_server_info(Version v) {
  W w(1);
  const std::string name = "Motive";
  for (size_t i = 0; i < 256; ++i) w.u8(i < name.size() ? static_cast<uint8_t>(name[i]) : 0);
  for (uint8_t x : {3, 1, 2, 0}) w.u8(x);  // app version 3.1.2.0
  for (uint8_t x : {v.major, v.minor, uint8_t{0}, uint8_t{0}}) w.u8(x);
  w.u64(10'000'000);  // high-resolution clock frequency
  w.u16(1511);        // data port
  w.u8(0);            // unicast
  for (uint8_t x : {239, 255, 42, 99}) w.u8(x);
  return w.packet();
}

// MODELDEF: a marker set, the two rigid bodies "drone" (3) and "wand" (9), a skeleton with two
// bones, a force plate, a device, a camera (4.x) and an unknown type (4.1, skipped by its bytes).
Golden golden_model_definitions(Version v, int32_t unknown_type_in_3x = -1) {
  const bool bc = counted(v);
  W w(5);
  int32_t n = 6 + (v.major >= 4 ? 1 : 0) + (bc ? 1 : 0) + (unknown_type_in_3x >= 0 ? 1 : 0);
  w.count(n);
  auto dataset = [&](int32_t type, auto&& body) {
    w.i32(type);
    const size_t h = bc ? w.hole() : 0;
    body();
    if (bc) w.fill_length(h);
  };
  auto rb = [&](std::string_view name, int32_t id, int32_t parent, int markers) {
    w.str(name);
    w.i32(id);
    w.i32(parent);
    w.f3(0.f, 0.f, 0.f);
    w.count(markers);
    for (int m = 0; m < markers; ++m) w.f3(0.01f * static_cast<float>(m), 0.02f, 0.f);
    for (int m = 0; m < markers; ++m) w.i32(m + 10);
    if (v.major >= 4)
      for (int m = 0; m < markers; ++m) w.str("Marker" + std::to_string(m + 1));
  };
  dataset(0, [&] {
    w.str("drone");
    w.count(2);
    w.str("drone_1");
    w.str("drone_2");
  });
  dataset(1, [&] { rb("drone", 3, -1, 2); });
  dataset(1, [&] { rb("wand", 9, -1, 1); });
  dataset(2, [&] {
    w.str("skel");
    w.i32(40);
    w.count(2);
    rb("hip", 41, -1, 0);
    rb("spine", 42, 41, 1);
  });
  dataset(3, [&] {
    w.i32(1);
    w.str("FP123");
    w.f32(0.6f);
    w.f32(0.4f);
    w.f3(0.f, 0.f, 0.f);
    for (int i = 0; i < 144 + 12; ++i) w.f32(0.f);
    w.i32(1);
    w.i32(0);
    w.count(2);
    w.str("Fz");
    w.str("Mx");
  });
  dataset(4, [&] {
    w.i32(5);
    w.str("daq");
    w.str("SN5");
    w.i32(0);
    w.i32(1);
    w.count(1);
    w.str("analog0");
  });
  if (v.major >= 4)
    dataset(5, [&] {
      w.str("Prime 13");
      w.f3(1.f, 2.f, 3.f);
      for (float x : {0.f, 0.f, 0.f, 1.f}) w.f32(x);
    });
  if (bc)
    dataset(77, [&] {
      for (uint8_t x : {1, 2, 3, 4, 5}) w.u8(x);
    });
  if (unknown_type_in_3x >= 0) {
    w.i32(unknown_type_in_3x);
    w.i32(0);
  }
  return {w.packet(), w.counts()};
}

struct FrameSpec {
  int32_t frame_number = 1234;
  float body0_x = 1.0f;
  bool body1_nan = false;  // the untracked body's pose
  std::optional<int32_t> rigid_body_count;
  int32_t rigid_body_bytes_delta = 0;  // 4.1
  int16_t frame_params = 2;            // model list changed
};
constexpr uint64_t kMid = 1'000'000, kReceived = 1'020'000, kTransmit = 1'045'000;  // 4.5 ms at 10 MHz
const double kTimestamp = 12.345678;
const float kS = 0.70710677f;  // sin(45 deg) = cos(45 deg)

// FRAMEOFDATA with two marker sets, two other markers, rigid bodies 3 (tracked, rotated 90 deg about
// z) and 9 (untracked), a skeleton of two bones (one with a NaN pose: ignored), three labeled
// markers, a force plate, a device, and in 4.1 one asset (skipped by its bytes).
Golden golden_frame(Version v, const FrameSpec& s = {}) {
  const bool bc = counted(v);
  W w(7);
  w.i32(s.frame_number);
  auto list = [&](int32_t n, auto&& entries, int32_t delta = 0) {
    w.count(n);
    const size_t h = bc ? w.hole() : 0;
    entries();
    if (bc) w.fill_length(h, delta);
  };
  auto rb = [&](int32_t id, float x, float y, float z, float qx, float qy, float qz, float qw,
                int16_t params) {
    w.i32(id);
    w.f3(x, y, z);
    w.f32(qx);
    w.f32(qy);
    w.f32(qz);
    w.f32(qw);
    w.f32(0.00025f);
    w.i16(params);
  };
  list(2, [&] {
    w.str("drone");
    w.count(2);
    w.f3(1.f, 2.f, 3.f);
    w.f3(1.1f, 2.f, 3.f);
    w.str("all");
    w.count(3);
    for (int i = 0; i < 3; ++i) w.f3(0.f, 0.f, static_cast<float>(i));
  });
  list(2, [&] {
    w.f3(5.f, 5.f, 5.f);
    w.f3(6.f, 6.f, 6.f);
  });
  const float nan = std::numeric_limits<float>::quiet_NaN();
  list(
      s.rigid_body_count.value_or(2),
      [&] {
        rb(3, s.body0_x, 2.f, 3.f, 0.f, 0.f, kS, kS, 1);
        if (s.body1_nan)
          rb(9, nan, nan, nan, nan, nan, nan, nan, 0);
        else
          rb(9, -0.5f, 0.25f, 0.125f, 0.f, 0.f, 0.f, 1.f, 0);
      },
      s.rigid_body_bytes_delta);
  list(1, [&] {
    w.i32(40);
    w.count(2);
    rb(41, 0.f, 1.f, 0.f, 0.f, 0.f, 0.f, 1.f, 1);
    rb(42, nan, 0.f, 0.f, 0.f, 0.f, 0.f, 1.f, 1);  // a bone's pose is not ours to judge
  });
  if (bc)
    list(1, [&] {
      for (int i = 0; i < 10; ++i) w.u8(static_cast<uint8_t>(i));
    });
  list(3, [&] {
    for (int i = 0; i < 3; ++i) {
      w.i32(100 + i);
      w.f3(0.1f * static_cast<float>(i), 0.f, 0.f);
      w.f32(0.014f);
      w.i16(0);
      w.f32(0.0001f);
    }
  });
  list(1, [&] {  // force plate: 2 channels of 1 and 3 samples
    w.i32(1);
    w.count(2);
    w.count(1);
    w.f32(10.f);
    w.count(3);
    for (float x : {1.f, 2.f, 3.f}) w.f32(x);
  });
  list(1, [&] {  // device: 1 channel of 2 samples
    w.i32(5);
    w.count(1);
    w.count(2);
    w.f32(0.5f);
    w.f32(-0.5f);
  });
  w.u32(0x01020304);  // timecode
  w.u32(5);           // timecode subframe
  w.f64(kTimestamp);
  w.u64(kMid);
  w.u64(kReceived);
  w.u64(kTransmit);
  if (bc) {
    w.u32(7);
    w.u32(8);
  }
  w.i16(s.frame_params);
  w.i32(0);  // end of data
  return {w.packet(), w.counts()};
}

const Version kVersions[] = {{3, 0}, {3, 1}, {4, 0}, {4, 1}};

// ---- golden packets ----

class NatNetGolden : public testing::TestWithParam<Version> {};

TEST_P(NatNetGolden, ServerInfo) {
  const Version v = GetParam();
  const auto bytes = golden_server_info(v);
  ServerInfo info;
  ASSERT_EQ(parse_server_info(bytes.data(), bytes.size(), info), ParseError::None);
  EXPECT_EQ(info.app_name, "Motive");
  EXPECT_EQ(info.app_version, (std::array<uint8_t, 4>{3, 1, 2, 0}));
  EXPECT_EQ(info.natnet_version, (std::array<uint8_t, 4>{v.major, v.minor, 0, 0}));
  EXPECT_EQ(info.clock_frequency_hz, 10'000'000u);
  EXPECT_EQ(info.data_port, 1511);
  EXPECT_FALSE(info.multicast);
  EXPECT_EQ(info.multicast_group, (std::array<uint8_t, 4>{239, 255, 42, 99}));
  // Cut inside the 3.0+ fields: Truncated.
  auto cut = bytes;
  cut.resize(cut.size() - 3);
  cut[2] = static_cast<uint8_t>(cut.size() - 4);
  cut[3] = static_cast<uint8_t>((cut.size() - 4) >> 8);
  EXPECT_EQ(parse_server_info(cut.data(), cut.size(), info), ParseError::Truncated);
}

TEST_P(NatNetGolden, ModelDefinitions) {
  const Version v = GetParam();
  const auto g = golden_model_definitions(v);
  std::vector<RigidBodyDescription> defs;
  ASSERT_EQ(parse_model_definitions(g.bytes.data(), g.bytes.size(), v.major, v.minor, defs),
            ParseError::None);
  ASSERT_EQ(defs.size(), 2u);
  EXPECT_EQ(defs[0].name, "drone");
  EXPECT_EQ(defs[0].id, 3);
  EXPECT_EQ(defs[0].parent_id, -1);
  EXPECT_EQ(defs[1].name, "wand");
  EXPECT_EQ(defs[1].id, 9);
}

TEST_P(NatNetGolden, FrameOfData) {
  const Version v = GetParam();
  const auto g = golden_frame(v);
  FrameOfData f;
  ASSERT_EQ(parse_frame(g.bytes.data(), g.bytes.size(), v.major, v.minor, f), ParseError::None);
  EXPECT_EQ(f.frame_number, 1234);
  ASSERT_EQ(f.bodies.size(), 2u);
  const auto& a = f.bodies[0];
  EXPECT_EQ(a.id, 3);
  EXPECT_TRUE(a.name.empty());
  EXPECT_TRUE(a.tracked);
  EXPECT_NEAR((a.position - Eigen::Vector3d(1, 2, 3)).norm(), 0.0, 1e-6);
  // Scalar last on the wire -> Eigen's (w, x, y, z): 90 deg about z takes x to y.
  EXPECT_NEAR(a.orientation.w(), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(a.orientation.z(), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR((a.orientation * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-6);
  EXPECT_NEAR(a.mean_error_m, 0.00025, 1e-9);
  const auto& b = f.bodies[1];
  EXPECT_EQ(b.id, 9);
  EXPECT_FALSE(b.tracked);
  EXPECT_NEAR((b.position - Eigen::Vector3d(-0.5, 0.25, 0.125)).norm(), 0.0, 1e-7);
  EXPECT_EQ(f.timecode, 0x01020304u);
  EXPECT_EQ(f.timecode_subframe, 5u);
  EXPECT_DOUBLE_EQ(f.timestamp_s, kTimestamp);
  EXPECT_EQ(f.mid_exposure_ticks, kMid);
  EXPECT_EQ(f.data_received_ticks, kReceived);
  EXPECT_EQ(f.transmit_ticks, kTransmit);
  EXPECT_EQ(f.precision_timestamp_s, counted(v) ? 7u : 0u);
  EXPECT_EQ(f.precision_timestamp_frac, counted(v) ? 8u : 0u);
  EXPECT_TRUE(f.model_changed());
  EXPECT_FALSE(f.recording());
  const auto latency = system_latency_s(f, 10'000'000);
  ASSERT_TRUE(latency.has_value());
  EXPECT_NEAR(*latency, 0.0045, 1e-12);
}

TEST_P(NatNetGolden, RefusesBadFrames) {
  const Version v = GetParam();
  FrameOfData f;
  auto parse = [&](const std::vector<uint8_t>& p) {
    return parse_frame(p.data(), p.size(), v.major, v.minor, f);
  };

  FrameSpec nan;
  nan.body0_x = std::numeric_limits<float>::infinity();
  EXPECT_EQ(parse(golden_frame(v, nan).bytes), ParseError::NotFinite);

  FrameSpec untracked_nan;  // an untracked body's NaN pose is not an error: delivered untracked
  untracked_nan.body1_nan = true;
  ASSERT_EQ(parse(golden_frame(v, untracked_nan).bytes), ParseError::None);
  EXPECT_FALSE(f.bodies[1].tracked);
  EXPECT_TRUE(f.bodies[1].position.allFinite());

  for (int32_t huge : {std::numeric_limits<int32_t>::max(), -1, 100000}) {
    FrameSpec s;
    s.rigid_body_count = huge;
    EXPECT_EQ(parse(golden_frame(v, s).bytes), ParseError::HugeCount) << huge;
  }
  FrameSpec plausible;  // 1000 bodies would fit a packet, not this one
  plausible.rigid_body_count = 1000;
  EXPECT_EQ(parse(golden_frame(v, plausible).bytes),
            counted(v) ? ParseError::BadSize : ParseError::Truncated);

  if (counted(v)) {
    for (int32_t delta : {-1, 1, 38}) {
      FrameSpec s;
      s.rigid_body_bytes_delta = delta;
      EXPECT_EQ(parse(golden_frame(v, s).bytes), ParseError::BadSize) << delta;
    }
  }

  auto good = golden_frame(v).bytes;
  auto longer = good;  // one byte beyond end_of_data, header agreeing
  longer.push_back(0);
  longer[2] = static_cast<uint8_t>(longer.size() - 4);
  longer[3] = static_cast<uint8_t>((longer.size() - 4) >> 8);
  EXPECT_EQ(parse(longer), ParseError::BadSize);
  auto header_short = good;  // datagram longer than its header says
  header_short.push_back(0);
  EXPECT_EQ(parse(header_short), ParseError::BadSize);
  auto cut = good;  // datagram shorter than its header says
  cut.pop_back();
  EXPECT_EQ(parse(cut), ParseError::Truncated);
  auto other = good;
  other[0] = 8;
  EXPECT_EQ(parse(other), ParseError::UnknownMessage);
  EXPECT_EQ(parse_frame(good.data(), 3, v.major, v.minor, f), ParseError::Truncated);
  EXPECT_EQ(parse_frame(nullptr, 0, v.major, v.minor, f), ParseError::Truncated);
}

TEST_P(NatNetGolden, RefusesBadModelDefinitions) {
  const Version v = GetParam();
  std::vector<RigidBodyDescription> defs;
  const auto with_unknown = golden_model_definitions(v, 42).bytes;
  const auto e = parse_model_definitions(with_unknown.data(), with_unknown.size(), v.major, v.minor, defs);
  // Before 4.1 an unknown type cannot be skipped; in 4.1 it is skipped by its byte count (here 0).
  EXPECT_EQ(e, counted(v) ? ParseError::None : ParseError::UnknownMessage);
  if (counted(v)) {
    EXPECT_EQ(defs.size(), 2u);
  }
  auto g = golden_model_definitions(v).bytes;
  g[4] = 0xff;  // dataset count 0x7fffffff: beyond any packet
  g[5] = 0xff;
  g[6] = 0xff;
  g[7] = 0x7f;
  EXPECT_EQ(parse_model_definitions(g.data(), g.size(), v.major, v.minor, defs), ParseError::HugeCount);
}

INSTANTIATE_TEST_SUITE_P(Versions, NatNetGolden, testing::ValuesIn(kVersions), version_name);

TEST(NatNetParser, VersionsOutsideThreeZeroToFourOneAreRefused) {
  const auto g = golden_frame({4, 1});
  FrameOfData f;
  std::vector<RigidBodyDescription> defs;
  for (Version v : {Version{2, 9}, Version{1, 0}, Version{4, 2}, Version{5, 0}}) {
    EXPECT_EQ(parse_frame(g.bytes.data(), g.bytes.size(), v.major, v.minor, f), ParseError::BadVersion);
    const auto m = golden_model_definitions({4, 1});
    EXPECT_EQ(parse_model_definitions(m.bytes.data(), m.bytes.size(), v.major, v.minor, defs),
              ParseError::BadVersion);
  }
  EXPECT_TRUE(supported_version(3, 0));
  EXPECT_TRUE(supported_version(3, 1));
  EXPECT_TRUE(supported_version(4, 0));
  EXPECT_TRUE(supported_version(4, 1));
  EXPECT_FALSE(supported_version(4, 2));
}

TEST(NatNetParser, LatencyNeedsTicksAndFrequency) {
  FrameOfData f;
  f.mid_exposure_ticks = 100;
  f.transmit_ticks = 150;
  EXPECT_NEAR(*system_latency_s(f, 1000), 0.05, 1e-12);
  EXPECT_FALSE(system_latency_s(f, 0).has_value());
  f.transmit_ticks = 50;
  EXPECT_FALSE(system_latency_s(f, 1000).has_value());
  f.transmit_ticks = 0;
  EXPECT_FALSE(system_latency_s(f, 1000).has_value());
  f.transmit_ticks = 150;
  f.mid_exposure_ticks = 0;
  EXPECT_FALSE(system_latency_s(f, 1000).has_value());
}

TEST(NatNetParser, HeaderChecks) {
  Header h;
  const uint8_t too_big[] = {7, 0, 0xff, 0xff};
  EXPECT_EQ(parse_header(too_big, 4, h), ParseError::BadSize);
  const uint8_t empty_ok[] = {10, 0, 0, 0};
  EXPECT_EQ(parse_header(empty_ok, 4, h), ParseError::None);
  EXPECT_EQ(h.id, 10);
  EXPECT_EQ(parse_header(empty_ok, 2, h), ParseError::Truncated);
}

// ---- emulator <-> client on 127.0.0.1 ----

// The emulator serviced by a background thread.
class ServedEmulator {
 public:
  explicit ServedEmulator(ServerConfig c) : server(std::move(c)) {}
  bool start() {
    std::string why;
    if (!server.start(&why)) {
      ADD_FAILURE() << why;
      return false;
    }
    thread_ = std::thread([this] {
      while (!stop_) server.service(2ms);
    });
    return true;
  }
  ~ServedEmulator() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  NatNetServer server;

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

ServerConfig loopback_server(Version v) {
  ServerConfig c;
  c.bind_address = "127.0.0.1";
  c.command_port = 0;
  c.major = v.major;
  c.minor = v.minor;
  return c;
}
ClientConfig loopback_client(uint16_t port) {
  ClientConfig c;
  c.server_address = "127.0.0.1";
  c.command_port = port;
  c.local_address = "127.0.0.1";
  c.keepalive_period_s = 0.05;
  c.connect_timeout_s = 3.0;
  return c;
}

std::vector<RigidBody> poses(int i, bool with_probe = false) {
  std::vector<RigidBody> out(2);
  out[0].id = 1;
  out[0].position = Eigen::Vector3d(0.1 * i, -0.2, 1.0 + 0.01 * i);
  out[0].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()) *
                                          Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitX()));
  out[1].id = 7;
  out[1].position = Eigen::Vector3d(-1.0, 0.5 * i, 0.25);
  out[1].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(-0.2 * i, Eigen::Vector3d::UnitY()));
  out[1].tracked = (i % 3) != 0;
  if (with_probe) {
    RigidBody p;
    p.id = 12;
    p.position = Eigen::Vector3d(3, 3, 3);
    out.push_back(p);
  }
  return out;
}

void expect_same_bodies(const Frame& f, const std::vector<RigidBody>& sent) {
  ASSERT_EQ(f.bodies.size(), sent.size());
  for (size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(f.bodies[i].id, sent[i].id);
    EXPECT_EQ(f.bodies[i].tracked, sent[i].tracked);
    EXPECT_LT((f.bodies[i].position - sent[i].position).norm(), 1e-6);
    EXPECT_LT((f.bodies[i].orientation.coeffs() - sent[i].orientation.coeffs()).norm(), 1e-6);
  }
}

class NatNetRoundTrip : public testing::TestWithParam<Version> {};

TEST_P(NatNetRoundTrip, FramesFaultsAndModelChanges) {
  const Version v = GetParam();
  ServedEmulator emu(loopback_server(v));
  emu.server.set_bodies({{"drone", 1, -1}, {"wand", 7, -1}});
  ASSERT_TRUE(emu.start());
  NatNetClient client(loopback_client(emu.server.port()));
  std::string why;
  ASSERT_TRUE(client.connect(&why)) << why;
  EXPECT_EQ(client.server().natnet_version[0], v.major);
  EXPECT_EQ(client.server().natnet_version[1], v.minor);
  EXPECT_EQ(client.server().app_name, "pf-mocap-emulator");
  EXPECT_EQ(client.server().clock_frequency_hz, 10'000'000u);
  ASSERT_EQ(client.bodies().size(), 2u);
  EXPECT_EQ(client.bodies()[0].name, "drone");
  EXPECT_EQ(client.bodies()[1].name, "wand");

  int32_t last = 0;
  auto send_and_poll = [&](int i, double latency, bool with_probe = false) -> std::optional<Frame> {
    const auto sent = poses(i, with_probe);
    EXPECT_TRUE(emu.server.send_frame(sent, latency));
    auto f = client.poll(2000ms);
    if (f) last = static_cast<int32_t>(f->frame_number);
    return f;
  };

  for (int i = 0; i < 20; ++i) {
    const double latency = 0.004 + 0.0005 * i;
    const auto f = send_and_poll(i, latency);
    ASSERT_TRUE(f.has_value()) << i;
    EXPECT_EQ(f->frame_number, static_cast<uint64_t>(emu.server.last_frame_number()));
    expect_same_bodies(*f, poses(i));
    EXPECT_EQ(f->bodies[0].name, "drone");
    EXPECT_EQ(f->bodies[1].name, "wand");
    ASSERT_TRUE(f->latency_s.has_value());
    EXPECT_NEAR(*f->latency_s, latency, 1e-6);
    EXPECT_EQ(f->capture_ns, f->received_ns - static_cast<uint64_t>(std::llround(*f->latency_s * 1e9)));
    EXPECT_GT(f->received_ns, 1'600'000'000ull * 1'000'000'000ull);  // CLOCK_REALTIME
  }
  EXPECT_EQ(client.counters().frames, 20u);
  EXPECT_EQ(client.counters().rejected, 0u);

  // A duplicate is dropped and counted; the next frame comes through.
  ASSERT_TRUE(emu.server.resend_last_frame());
  EXPECT_FALSE(client.poll(50ms).has_value());
  EXPECT_EQ(client.counters().duplicates, 1u);
  {
    const auto f = send_and_poll(20, 0.004);
    ASSERT_TRUE(f.has_value());
  }

  // Faults that must be refused: the bad frame is counted by reason and the client goes on.
  const std::pair<NatNetServer::Fault, std::optional<ParseError>> refused[] = {
      {NatNetServer::Fault::Truncated, ParseError::Truncated},
      {NatNetServer::Fault::WrongCount, counted(v) ? std::optional(ParseError::BadSize) : std::nullopt},
      {NatNetServer::Fault::NaN, ParseError::NotFinite},
  };
  for (const auto& [fault, reason] : refused) {
    const auto before = client.counters();
    emu.server.inject(fault);
    ASSERT_TRUE(emu.server.send_frame(poses(30), 0.004));
    const int32_t bad_number = emu.server.last_frame_number();
    const auto f = send_and_poll(31, 0.004);
    ASSERT_TRUE(f.has_value()) << static_cast<int>(fault);
    EXPECT_EQ(f->frame_number, static_cast<uint64_t>(bad_number + 1));
    EXPECT_EQ(client.counters().rejected, before.rejected + 1) << static_cast<int>(fault);
    if (reason) {
      const auto it = client.counters().by_reason.find(*reason);
      ASSERT_NE(it, client.counters().by_reason.end());
      const auto was = before.by_reason.count(*reason) ? before.by_reason.at(*reason) : 0;
      EXPECT_EQ(it->second, was + 1);
    }
  }

  // Tracking lost: delivered, every body untracked; then tracked again.
  emu.server.inject(NatNetServer::Fault::TrackingLost);
  {
    const auto f = send_and_poll(1, 0.004);
    ASSERT_TRUE(f.has_value());
    for (const auto& b : f->bodies) EXPECT_FALSE(b.tracked);
    const auto g = send_and_poll(1, 0.004);
    ASSERT_TRUE(g.has_value());
    EXPECT_TRUE(g->bodies[0].tracked);
  }

  // A frame jump: delivered, the gap visible, counting on from there.
  {
    const int32_t before = last;
    emu.server.inject(NatNetServer::Fault::FrameJump);
    const auto f = send_and_poll(2, 0.004);
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ(static_cast<int32_t>(f->frame_number), before + 101);
    const auto g = send_and_poll(3, 0.004);
    ASSERT_TRUE(g.has_value());
    EXPECT_EQ(static_cast<int32_t>(g->frame_number), before + 102);
  }

  // The model list changes: the client asks again and names the new body.
  emu.server.set_bodies({{"drone", 1, -1}, {"wand", 7, -1}, {"probe", 12, -1}});
  bool named = false;
  for (int i = 0; i < 100 && !named; ++i) {
    const auto f = send_and_poll(4, 0.004, true);
    ASSERT_TRUE(f.has_value());
    named = f->bodies.size() == 3 && f->bodies[2].name == "probe";
    if (!named) std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(named);
  EXPECT_EQ(client.bodies().size(), 3u);
  EXPECT_GE(client.counters().model_requests, 1u);

  // Keepalives go out on schedule while nothing arrives.
  EXPECT_FALSE(client.poll(150ms).has_value());
  EXPECT_GE(client.counters().keepalives, 2u);
  for (int i = 0; i < 100 && emu.server.stats().keepalives == 0; ++i) std::this_thread::sleep_for(5ms);
  EXPECT_GE(emu.server.stats().keepalives, 1u);

  // Still alive after all of it.
  const auto f = send_and_poll(5, 0.002);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(*f->latency_s, 0.002, 1e-6);
  EXPECT_EQ(client.counters().foreign, 0u);
}

INSTANTIATE_TEST_SUITE_P(Versions, NatNetRoundTrip, testing::ValuesIn(kVersions), version_name);

uint16_t free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

TEST(NatNetClient, FramesOnBothSocketsAreCountedOnce) {
  const uint16_t data_port = free_udp_port();
  ServerConfig sc = loopback_server({4, 1});
  sc.client_data_port = data_port;
  ServedEmulator emu(sc);
  emu.server.set_bodies({{"drone", 1, -1}, {"wand", 7, -1}});
  ASSERT_TRUE(emu.start());
  ClientConfig cc = loopback_client(emu.server.port());
  cc.local_data_port = data_port;
  NatNetClient client(cc);
  std::string why;
  ASSERT_TRUE(client.connect(&why)) << why;
  uint64_t got = 0;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(emu.server.send_frame(poses(i), 0.003));
    // Both copies are in (or on their way) before the next frame: poll until this number is seen.
    const auto f = client.poll(1000ms);
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ(f->frame_number, static_cast<uint64_t>(emu.server.last_frame_number()));
    ++got;
  }
  EXPECT_FALSE(client.poll(50ms).has_value());  // the last frame's second copy
  EXPECT_EQ(client.counters().frames, got);
  EXPECT_EQ(client.counters().duplicates, got);
  EXPECT_EQ(client.counters().rejected, 0u);
}

TEST(NatNetClient, ConnectTimesOutWithoutServer) {
  // A bound socket that never answers.
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ClientConfig cc = loopback_client(ntohs(a.sin_port));
  cc.connect_timeout_s = 0.3;
  NatNetClient client(cc);
  std::string why;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(client.connect(&why));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  EXPECT_NE(why.find("SERVERINFO"), std::string::npos) << why;
  EXPECT_FALSE(client.poll(10ms).has_value());
  ::close(fd);
}

TEST(NatNetClient, RefusesUnsupportedServerVersion) {
  ServedEmulator emu(loopback_server({4, 2}));
  emu.server.set_bodies({{"drone", 1, -1}});
  ASSERT_TRUE(emu.start());
  NatNetClient client(loopback_client(emu.server.port()));
  std::string why;
  EXPECT_FALSE(client.connect(&why));
  EXPECT_NE(why.find("4.2"), std::string::npos) << why;
}

TEST(NatNetClient, RefusesBadAddresses) {
  ClientConfig cc;
  cc.server_address = "not-an-address";
  NatNetClient client(cc);
  std::string why;
  EXPECT_FALSE(client.connect(&why));
  EXPECT_NE(why.find("IPv4"), std::string::npos) << why;
}

// ---- fuzz ----

// One mutation of `base`, chosen by `rng`: bit flips, a huge value written over a count (or anywhere),
// a random header size, a random datagram length (cut, or grown with random bytes), or several.
std::vector<uint8_t> mutate(const Golden& base, std::mt19937_64& rng) {
  std::vector<uint8_t> p = base.bytes;
  auto pick = [&](size_t n) { return static_cast<size_t>(rng() % n); };
  const int kinds = 1 + static_cast<int>(pick(3) == 0 ? 1 + pick(2) : 0);
  for (int k = 0; k < kinds; ++k) {
    switch (pick(4)) {
      case 0: {  // bit flips
        const size_t flips = 1 + pick(8);
        for (size_t i = 0; i < flips && !p.empty(); ++i)
          p[pick(p.size())] ^= static_cast<uint8_t>(1u << pick(8));
        break;
      }
      case 1: {  // a huge (or just wrong) count
        static const int32_t values[] = {std::numeric_limits<int32_t>::max(),
                                         std::numeric_limits<int32_t>::min(),
                                         -1,
                                         65504,
                                         1 << 20,
                                         16383,
                                         2,
                                         0};
        int32_t v = pick(4) == 0 ? static_cast<int32_t>(rng()) : values[pick(std::size(values))];
        size_t at = pick(3) != 0 && !base.count_offsets.empty()
                        ? base.count_offsets[pick(base.count_offsets.size())]
                        : (p.size() > 4 ? pick(p.size() - 3) : 0);
        for (int i = 0; i < 4 && at + i < p.size(); ++i)
          p[at + i] = static_cast<uint8_t>(static_cast<uint32_t>(v) >> (8 * i));
        break;
      }
      case 2: {  // header size
        if (p.size() < 4) break;
        const uint16_t n =
            pick(2) == 0 ? static_cast<uint16_t>(rng()) : static_cast<uint16_t>(p.size() - 4 + pick(9) - 4);
        p[2] = static_cast<uint8_t>(n);
        p[3] = static_cast<uint8_t>(n >> 8);
        break;
      }
      default: {  // datagram length, header following it or not
        if (pick(2) == 0) {
          p.resize(pick(p.size() + 1));
        } else {
          const size_t extra = 1 + pick(pick(8) == 0 ? 70000 : 64);
          for (size_t i = 0; i < extra; ++i) p.push_back(static_cast<uint8_t>(rng()));
        }
        if (p.size() >= 4 && pick(2) == 0) {
          const size_t n = std::min<size_t>(p.size() - 4, 0xffff);
          p[2] = static_cast<uint8_t>(n);
          p[3] = static_cast<uint8_t>(n >> 8);
        }
        break;
      }
    }
  }
  return p;
}

class NatNetFuzz : public testing::TestWithParam<Version> {};

TEST_P(NatNetFuzz, TruncationAtEveryLength) {
  const Version v = GetParam();
  FrameOfData f;
  std::vector<RigidBodyDescription> defs;
  for (const bool model : {false, true}) {
    const auto g = model ? golden_model_definitions(v) : golden_frame(v);
    auto parse = [&](const std::vector<uint8_t>& p) {
      return model ? parse_model_definitions(p.data(), p.size(), v.major, v.minor, defs)
                   : parse_frame(p.data(), p.size(), v.major, v.minor, f);
    };
    for (size_t len = 0; len < g.bytes.size(); ++len) {
      std::vector<uint8_t> cut(g.bytes.begin(), g.bytes.begin() + static_cast<std::ptrdiff_t>(len));
      EXPECT_EQ(parse(cut), ParseError::Truncated) << "model " << model << " length " << len;
      if (len >= 4) {  // the header agreeing with the cut: the data runs out
        cut[2] = static_cast<uint8_t>(len - 4);
        cut[3] = static_cast<uint8_t>((len - 4) >> 8);
        EXPECT_NE(parse(cut), ParseError::None) << "model " << model << " length " << len;
      }
    }
  }
}

TEST_P(NatNetFuzz, MutatedPacketsAreRefusedAndCounted) {
  const Version v = GetParam();
  constexpr int kPackets = 100'000;
  std::mt19937_64 rng(0x5eed0000u + v.major * 16u + v.minor);
  const Golden frame = golden_frame(v), models = golden_model_definitions(v);

  NatNetClient client(ClientConfig{});  // never connected: fed through ingest()
  const auto info = golden_server_info(v);
  client.ingest(info.data(), info.size(), 1);
  ASSERT_EQ(client.counters().rejected, 0u);

  std::map<ParseError, uint64_t> direct, expected;  // all mutations / those the client sees
  uint64_t accepted_models = 0;
  FrameOfData f;
  std::vector<RigidBodyDescription> defs;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kPackets; ++i) {
    const bool model = (i % 2) == 1;
    auto p = mutate(model ? models : frame, rng);
    auto parse = [&](const std::vector<uint8_t>& q) {
      return model ? parse_model_definitions(q.data(), q.size(), v.major, v.minor, defs)
                   : parse_frame(q.data(), q.size(), v.major, v.minor, f);
    };
    ++direct[parse(p)];
    // The client routes by message id: give it the intended id so its verdict can be predicted.
    if (p.size() >= 2) {
      p[0] = model ? 5 : 7;
      p[1] = 0;
    }
    const ParseError e = p.size() < 4 ? ParseError::Truncated : parse(p);
    if (e != ParseError::None) ++expected[e];
    if (e == ParseError::None && model) ++accepted_models;
    client.ingest(p.data(), p.size(), 1'000'000'000ull + static_cast<uint64_t>(i));
    if ((i & 1023) == 0) (void)client.poll(0ms);  // take what is pending now and then
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("seconds", std::to_string(seconds));

  uint64_t total = 0;
  for (const auto& [e, n] : direct) total += n;
  EXPECT_EQ(total, static_cast<uint64_t>(kPackets));
  EXPECT_GT(direct[ParseError::None], 0u);  // some mutations stay valid (a float bit, a timecode)
  for (ParseError e : {ParseError::Truncated, ParseError::BadSize, ParseError::HugeCount})
    EXPECT_GT(direct[e], 100u) << to_string(e);

  const auto& c = client.counters();
  EXPECT_EQ(c.packets, static_cast<uint64_t>(kPackets) + 1);
  uint64_t rejected = 0;
  for (const auto& [e, n] : expected) rejected += n;
  EXPECT_EQ(c.rejected, rejected);
  EXPECT_EQ(c.by_reason, expected);
  EXPECT_EQ(c.frames + c.duplicates + c.rejected + accepted_models, static_cast<uint64_t>(kPackets));
  EXPECT_LT(seconds, 10.0);
}

INSTANTIATE_TEST_SUITE_P(Versions, NatNetFuzz, testing::ValuesIn(kVersions), version_name);

}  // namespace
}  // namespace pf::mocap_source::natnet
