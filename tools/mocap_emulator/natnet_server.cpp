#include "mocap_emulator/natnet_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

namespace pf::mocap_source::natnet {

namespace {

// Message ids and model types, as NATNET.md lists them (deliberately not taken from the parser).
enum : uint16_t {
  MsgConnect = 0,
  MsgServerInfo = 1,
  MsgRequestModelDef = 4,
  MsgModelDef = 5,
  MsgFrame = 7,
  MsgDisconnect = 9,
  MsgKeepAlive = 10
};
enum : int32_t {
  DescMarkerSet = 0,
  DescRigidBody = 1,
  DescSkeleton = 2,
  DescForcePlate = 3,
  DescDevice = 4,
  DescCamera = 5,
  DescNobodyKnows = 9
};

// Little-endian packet writer with back-patched length fields.
class Packet {
 public:
  explicit Packet(uint16_t message) {
    put16(message);
    put16(0);  // payload bytes, patched by finish()
  }
  void put8(uint8_t v) { b_.push_back(v); }
  void put16(uint16_t v) { putn(v, 2); }
  void put32(uint32_t v) { putn(v, 4); }
  void puti32(int32_t v) { putn(static_cast<uint32_t>(v), 4); }
  void puti16(int16_t v) { putn(static_cast<uint16_t>(v), 2); }
  void put64(uint64_t v) { putn(v, 8); }
  void putf(float v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    put32(u);
  }
  void putd(double v) {
    uint64_t u;
    std::memcpy(&u, &v, 8);
    put64(u);
  }
  void putf3(float a, float b, float c) {
    putf(a);
    putf(b);
    putf(c);
  }
  void text(const std::string& s) {  // NUL-terminated
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  void fixed_text(const std::string& s, size_t n) {  // char[n], NUL-padded
    for (size_t i = 0; i < n; ++i) b_.push_back(i < s.size() && i + 1 < n ? static_cast<uint8_t>(s[i]) : 0);
  }
  // A placeholder int32 whose value becomes the number of bytes written after it (until close()).
  size_t open_length() {
    const size_t at = b_.size();
    puti32(0);
    return at;
  }
  void close_length(size_t at) { patch32(at, static_cast<uint32_t>(b_.size() - at - 4)); }
  void patch32(size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b_[at + i] = static_cast<uint8_t>(v >> (8 * i));
  }
  std::vector<uint8_t> finish() {
    const size_t payload = b_.size() - 4;
    b_[2] = static_cast<uint8_t>(payload);
    b_[3] = static_cast<uint8_t>(payload >> 8);
    return std::move(b_);
  }

 private:
  void putn(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t> b_;
};

// NatNet 4.1 put a byte count after every list count and model type.
bool with_lengths(uint8_t major, uint8_t minor) { return major > 4 || (major == 4 && minor > 0); }

// Writes the rigid-body frame record: id, position, quaternion (x, y, z, w), mean error, params.
void body_record(Packet& p, int32_t id, const Eigen::Vector3d& pos, const Eigen::Quaterniond& q,
                 float x_override, bool use_override, bool tracked) {
  p.puti32(id);
  p.putf3(use_override ? x_override : static_cast<float>(pos.x()), static_cast<float>(pos.y()),
          static_cast<float>(pos.z()));
  p.putf(static_cast<float>(q.x()));
  p.putf(static_cast<float>(q.y()));
  p.putf(static_cast<float>(q.z()));
  p.putf(static_cast<float>(q.w()));
  p.putf(0.0005f);  // mean marker error [m]
  p.puti16(tracked ? 1 : 0);
}

}  // namespace

NatNetServer::NatNetServer(ServerConfig config) : config_(std::move(config)) {}

NatNetServer::~NatNetServer() { stop(); }

bool NatNetServer::start(std::string* why) {
  std::lock_guard<std::mutex> lock(mu_);
  if (fd_ >= 0) return true;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(config_.command_port);
  if (inet_pton(AF_INET, config_.bind_address.c_str(), &a.sin_addr) != 1) {
    if (why != nullptr) *why = "not an IPv4 address: " + config_.bind_address;
    return false;
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    if (why != nullptr) *why = std::string("socket/bind: ") + std::strerror(errno);
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    return false;
  }
  socklen_t len = sizeof a;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  start_ticks_ = ticks_now();
  return true;
}

void NatNetServer::stop() {
  std::lock_guard<std::mutex> lock(mu_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  have_client_ = false;
}

uint16_t NatNetServer::port() const {
  std::lock_guard<std::mutex> lock(mu_);
  return port_;
}

void NatNetServer::set_bodies(std::vector<ModelBody> bodies) {
  std::lock_guard<std::mutex> lock(mu_);
  bodies_ = std::move(bodies);
  if (models_served_) models_changed_ = true;
}

bool NatNetServer::has_client() const {
  std::lock_guard<std::mutex> lock(mu_);
  return have_client_;
}

int32_t NatNetServer::last_frame_number() const {
  std::lock_guard<std::mutex> lock(mu_);
  return frame_number_;
}

NatNetServer::Stats NatNetServer::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

void NatNetServer::inject(Fault f) {
  std::lock_guard<std::mutex> lock(mu_);
  fault_ = f;
}

uint64_t NatNetServer::ticks_now() const {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::steady_clock::now().time_since_epoch())
                      .count();
  return static_cast<uint64_t>(static_cast<long double>(ns) * config_.clock_frequency_hz / 1e9L) + 1000000;
}

void NatNetServer::service(std::chrono::milliseconds timeout) {
  int fd;
  {
    std::lock_guard<std::mutex> lock(mu_);
    fd = fd_;
  }
  if (fd < 0) return;
  pollfd pfd{fd, POLLIN, 0};
  (void)::poll(&pfd, 1, static_cast<int>(timeout.count()));

  std::lock_guard<std::mutex> lock(mu_);
  if (fd_ < 0) return;
  uint8_t buf[2048];
  for (int i = 0; i < 256; ++i) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        ::recvfrom(fd_, buf, sizeof buf, MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (n < 4) continue;
    const uint16_t id = static_cast<uint16_t>(buf[0] | (buf[1] << 8));
    auto reply = [&](const std::vector<uint8_t>& p) {
      (void)::sendto(fd_, p.data(), p.size(), 0, reinterpret_cast<sockaddr*>(&from), sizeof from);
    };
    auto remember = [&] {
      std::memcpy(client_.data(), &from, sizeof from);
      have_client_ = true;
    };
    switch (id) {
      case MsgConnect:
        ++stats_.connects;
        remember();
        reply(server_info());
        break;
      case MsgKeepAlive:
        ++stats_.keepalives;
        remember();
        break;
      case MsgRequestModelDef:
        ++stats_.model_requests;
        reply(model_definitions());
        models_served_ = true;
        break;
      case MsgDisconnect:
        have_client_ = false;
        break;
      default:
        ++stats_.other_requests;
        break;
    }
  }
}

std::vector<uint8_t> NatNetServer::server_info() const {
  Packet p(MsgServerInfo);
  p.fixed_text(config_.app_name, 256);
  for (uint8_t v : {3, 1, 0, 0}) p.put8(v);  // application version
  for (uint8_t v : {config_.major, config_.minor, uint8_t{0}, uint8_t{0}}) p.put8(v);
  if (config_.major >= 3) {
    p.put64(static_cast<uint64_t>(std::llround(config_.clock_frequency_hz)));
    p.put16(1511);  // data port
    p.put8(0);      // unicast
    for (uint8_t v : {239, 255, 42, 99}) p.put8(v);
  }
  return p.finish();
}

std::vector<uint8_t> NatNetServer::model_definitions() const {
  const bool lengths = with_lengths(config_.major, config_.minor);
  const bool names = config_.major >= 4;
  Packet p(MsgModelDef);
  const size_t count_at = p.open_length();  // reused as a plain slot: patched with the count below
  int32_t count = 0;
  auto dataset = [&](int32_t type, auto&& body) {
    p.puti32(type);
    size_t len_at = 0;
    if (lengths) len_at = p.open_length();
    body();
    if (lengths) p.close_length(len_at);
    ++count;
  };
  auto rigid_body = [&](const std::string& name, int32_t id, int32_t parent, int markers) {
    p.text(name);
    p.puti32(id);
    p.puti32(parent);
    p.putf3(0.f, 0.f, 0.f);  // offset from the parent
    p.puti32(markers);
    for (int m = 0; m < markers; ++m) p.putf3(0.01f * static_cast<float>(m + 1), 0.f, 0.02f);
    for (int m = 0; m < markers; ++m) p.puti32(m + 1);  // active labels
    if (names)
      for (int m = 0; m < markers; ++m) p.text(name + "_m" + std::to_string(m + 1));
  };

  dataset(DescMarkerSet, [&] {
    p.text("all");
    p.puti32(static_cast<int32_t>(bodies_.size()));
    for (const auto& b : bodies_) p.text(b.name + "_marker");
  });
  for (const auto& b : bodies_) dataset(DescRigidBody, [&] { rigid_body(b.name, b.id, b.parent_id, 3); });
  dataset(DescSkeleton, [&] {
    p.text("skeleton");
    p.puti32(500);
    p.puti32(1);
    rigid_body("skeleton_hip", 501, -1, 0);
  });
  dataset(DescForcePlate, [&] {
    p.puti32(1);
    p.text("FP-0001");
    p.putf(0.6f);
    p.putf(0.4f);
    p.putf3(0.f, 0.f, -0.04f);
    for (int i = 0; i < 144; ++i) p.putf(i % 13 == 0 ? 1.f : 0.f);      // calibration matrix
    for (int i = 0; i < 12; ++i) p.putf(0.1f * static_cast<float>(i));  // corners
    p.puti32(4);                                                        // plate type
    p.puti32(0);                                                        // calibrated force data
    p.puti32(3);
    for (const char* c : {"Fx", "Fy", "Fz"}) p.text(c);
  });
  dataset(DescDevice, [&] {
    p.puti32(2);
    p.text("emg");
    p.text("EMG-7");
    p.puti32(1);
    p.puti32(0);
    p.puti32(2);
    for (const char* c : {"ch1", "ch2"}) p.text(c);
  });
  if (config_.major >= 4)
    dataset(DescCamera, [&] {
      p.text("cam-1");
      p.putf3(1.f, 2.f, 3.f);
      for (float v : {0.f, 0.f, 0.f, 1.f}) p.putf(v);
    });
  if (lengths)
    dataset(DescNobodyKnows, [&] {
      for (int i = 0; i < 12; ++i) p.put8(static_cast<uint8_t>(0xA0 + i));
    });
  p.patch32(count_at, static_cast<uint32_t>(count));
  return p.finish();
}

std::vector<uint8_t> NatNetServer::frame(const std::vector<RigidBody>& bodies, double latency_s,
                                         Fault fault) {
  const bool lengths = with_lengths(config_.major, config_.minor);
  if (fault == Fault::FrameJump) frame_number_ += 100;
  ++frame_number_;

  Packet p(MsgFrame);
  p.puti32(frame_number_);
  // A list: its count, from 4.1 its byte count, then what `entries` writes.
  auto list = [&](int32_t n, auto&& entries) {
    p.puti32(n);
    size_t len_at = 0;
    if (lengths) len_at = p.open_length();
    entries();
    if (lengths) p.close_length(len_at);
  };
  const auto nb = static_cast<int32_t>(bodies.size());

  list(1, [&] {  // marker sets
    p.text("all");
    p.puti32(nb);
    for (const auto& b : bodies)
      p.putf3(static_cast<float>(b.position.x()), static_cast<float>(b.position.y()),
              static_cast<float>(b.position.z()) + 0.02f);
  });
  list(1, [&] { p.putf3(9.f, 9.f, 0.f); });  // other markers
  list(fault == Fault::WrongCount ? nb + 1 : nb, [&] {
    for (size_t i = 0; i < bodies.size(); ++i) {
      const auto& b = bodies[i];
      const bool tracked =
          fault == Fault::NaN ? (i == 0 || b.tracked) : (fault != Fault::TrackingLost && b.tracked);
      body_record(p, b.id, b.position, b.orientation, std::numeric_limits<float>::quiet_NaN(),
                  fault == Fault::NaN && i == 0, tracked);
    }
  });
  list(1, [&] {  // skeletons
    p.puti32(500);
    p.puti32(1);
    body_record(p, 501, Eigen::Vector3d(0.1, 0.2, 1.0), Eigen::Quaterniond::Identity(), 0.f, false, true);
  });
  if (lengths) list(0, [] {});  // assets
  list(nb, [&] {                // labeled markers
    for (const auto& b : bodies) {
      p.puti32(b.id * 1000 + 1);
      p.putf3(static_cast<float>(b.position.x()), static_cast<float>(b.position.y()),
              static_cast<float>(b.position.z()) + 0.02f);
      p.putf(0.014f);  // size
      p.puti16(0);
      p.putf(0.0002f);  // residual
    }
  });
  list(1, [&] {  // force plates
    p.puti32(1);
    p.puti32(3);
    for (float v : {1.f, -2.f, 700.f}) {
      p.puti32(1);
      p.putf(v);
    }
  });
  list(1, [&] {  // devices
    p.puti32(2);
    p.puti32(2);
    for (int ch = 0; ch < 2; ++ch) {
      p.puti32(2);
      p.putf(0.5f);
      p.putf(-0.5f);
    }
  });

  const uint64_t transmit = ticks_now();
  const auto lag = static_cast<uint64_t>(std::llround(std::max(latency_s, 0.0) * config_.clock_frequency_hz));
  const uint64_t mid = transmit > lag ? transmit - lag : 1;
  const uint64_t received = mid + (transmit - mid) * 3 / 4;
  p.put32(0);  // timecode
  p.put32(0);  // timecode subframe
  p.putd((static_cast<double>(mid) - static_cast<double>(start_ticks_)) / config_.clock_frequency_hz);
  p.put64(mid);
  p.put64(received);
  p.put64(transmit);
  if (lengths) {
    p.put32(0);  // PTP seconds (unused)
    p.put32(0);  // PTP fraction
  }
  p.puti16(models_changed_ ? 2 : 0);
  models_changed_ = false;
  p.puti32(0);  // end of data
  std::vector<uint8_t> bytes = p.finish();
  if (fault == Fault::Truncated) bytes.resize(bytes.size() - 7);  // the header still says the full size
  return bytes;
}

bool NatNetServer::send_to_client(const std::vector<uint8_t>& packet) {
  if (fd_ < 0 || !have_client_) return false;
  sockaddr_in to;
  std::memcpy(&to, client_.data(), sizeof to);
  bool ok = ::sendto(fd_, packet.data(), packet.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) ==
            static_cast<ssize_t>(packet.size());
  if (config_.client_data_port != 0) {
    to.sin_port = htons(config_.client_data_port);
    ok = ::sendto(fd_, packet.data(), packet.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) ==
             static_cast<ssize_t>(packet.size()) &&
         ok;
  }
  return ok;
}

bool NatNetServer::send_frame(const std::vector<RigidBody>& bodies, double latency_s) {
  std::lock_guard<std::mutex> lock(mu_);
  if (fd_ < 0 || !have_client_) return false;
  const Fault fault = fault_;
  fault_ = Fault::None;
  last_packet_ = frame(bodies, latency_s, fault);
  ++stats_.frames_sent;
  return send_to_client(last_packet_);
}

bool NatNetServer::resend_last_frame() {
  std::lock_guard<std::mutex> lock(mu_);
  if (last_packet_.empty()) return false;
  return send_to_client(last_packet_);
}

}  // namespace pf::mocap_source::natnet
