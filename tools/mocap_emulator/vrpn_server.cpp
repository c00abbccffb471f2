#include "mocap_emulator/vrpn_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <limits>
#include <string_view>
#include <thread>

namespace pf::mocap_source::vrpn {

namespace {

// Protocol numbers, restated here on purpose (see the header): cookie 24 bytes, header 24 bytes,
// 8-byte alignment, system types -1 / -2, receive limit 64000 bytes of payload.
constexpr size_t kCookieBytes = 24;
constexpr size_t kHeaderBytes = 24;
constexpr size_t kPad = 8;
constexpr int32_t kDescribeSender = -1;
constexpr int32_t kDescribeType = -2;
constexpr uint32_t kPayloadLimit = 64000;
constexpr size_t kClientInputLimit = 1 << 20;
constexpr int32_t kUndescribedType = 1000;

// Server-side senders/types in a VRPN server's registration order: the connection's own first,
// then the tracker's, then the base class's.
constexpr std::string_view kControl = "VRPN Control";
constexpr std::string_view kTypes[] = {
    "VRPN_Connection_Got_First_Connection",
    "VRPN_Connection_Got_Connection",
    "VRPN_Connection_Dropped_Connection",
    "VRPN_Connection_Dropped_Last_Connection",
    "vrpn_Tracker Pos_Quat",
    "vrpn_Tracker Velocity",
    "vrpn_Tracker Acceleration",
    "vrpn_Base text_message",
    "vrpn_Base ping_message",
    "vrpn_Base pong_message",
};
constexpr int32_t kPosQuatId = 4;  // index of "vrpn_Tracker Pos_Quat" above

// Big-endian output.
class BeOut {
 public:
  void u32(uint32_t v) {
    bytes_.push_back(static_cast<uint8_t>((v >> 24) & 0xff));
    bytes_.push_back(static_cast<uint8_t>((v >> 16) & 0xff));
    bytes_.push_back(static_cast<uint8_t>((v >> 8) & 0xff));
    bytes_.push_back(static_cast<uint8_t>(v & 0xff));
  }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void f64(double v) {
    const auto bits = std::bit_cast<uint64_t>(v);
    u32(static_cast<uint32_t>(bits >> 32));
    u32(static_cast<uint32_t>(bits & 0xffffffffu));
  }
  void text(std::string_view s) { bytes_.insert(bytes_.end(), s.begin(), s.end()); }
  void zeros(size_t n) { bytes_.insert(bytes_.end(), n, 0); }
  std::vector<uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
};

uint32_t be32_at(const std::vector<uint8_t>& b, size_t at) {
  return (static_cast<uint32_t>(b[at]) << 24) | (static_cast<uint32_t>(b[at + 1]) << 16) |
         (static_cast<uint32_t>(b[at + 2]) << 8) | static_cast<uint32_t>(b[at + 3]);
}

std::vector<uint8_t> description_payload(std::string_view name) {
  BeOut o;
  o.u32(static_cast<uint32_t>(name.size() + 1));
  o.text(name);
  o.zeros(1);
  return std::move(o.bytes());
}

}  // namespace

VrpnServer::VrpnServer(ServerConfig config) : config_(std::move(config)) {}

VrpnServer::~VrpnServer() { stop(); }

bool VrpnServer::start(std::string* why) {
  stop();
  auto fail = [&](const std::string& what) {
    if (why) *why = what + ": " + std::strerror(errno);
    if (listen_fd_ >= 0) ::close(listen_fd_);
    listen_fd_ = -1;
    return false;
  };
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(config_.port);
  if (inet_pton(AF_INET, config_.address.c_str(), &addr.sin_addr) != 1) {
    if (why) *why = "not an IPv4 address: " + config_.address;
    return false;
  }
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) return fail("socket");
  const int one = 1;
  setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    return fail("bind " + config_.address + ":" + std::to_string(config_.port));
  if (::listen(listen_fd_, 16) != 0) return fail("listen");
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  if (getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &len) != 0) return fail("getsockname");
  bound_port_ = ntohs(bound.sin_port);
  return true;
}

void VrpnServer::stop() {
  std::lock_guard lock(mu_);
  while (!clients_.empty()) close_client(clients_.size() - 1);
  if (listen_fd_ >= 0) ::close(listen_fd_);
  listen_fd_ = -1;
}

void VrpnServer::close_client(size_t index) {
  ::close(clients_[index].fd);
  clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(index));
}

void VrpnServer::drop_clients() {
  std::lock_guard lock(mu_);
  while (!clients_.empty()) close_client(clients_.size() - 1);
}

size_t VrpnServer::clients() const {
  std::lock_guard lock(mu_);
  size_t n = 0;
  for (const auto& c : clients_) n += c.cookie_in ? 1 : 0;
  return n;
}

VrpnServer::Stats VrpnServer::stats() const {
  std::lock_guard lock(mu_);
  return stats_;
}

void VrpnServer::inject(Fault fault) {
  std::lock_guard lock(mu_);
  fault_ = fault;
}

std::vector<uint8_t> VrpnServer::message(int32_t sender, int32_t type, const std::vector<uint8_t>& payload,
                                         uint32_t length_field) {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  BeOut o;
  o.u32(length_field);
  o.u32(static_cast<uint32_t>(now.tv_sec));
  o.u32(static_cast<uint32_t>(now.tv_nsec / 1000));
  o.i32(sender);
  o.i32(type);
  o.u32(sequence_++);
  o.bytes().insert(o.bytes().end(), payload.begin(), payload.end());
  o.zeros((kPad - payload.size() % kPad) % kPad);
  return std::move(o.bytes());
}

void VrpnServer::queue_descriptions(Client& c) {
  auto add = [&](int32_t system_type, int32_t id, std::string_view name) {
    const auto payload = description_payload(name);
    const auto m = message(id, system_type, payload, static_cast<uint32_t>(kHeaderBytes + payload.size()));
    c.out.insert(c.out.end(), m.begin(), m.end());
  };
  add(kDescribeSender, 0, kControl);
  for (size_t i = 0; i < config_.trackers.size(); ++i)
    add(kDescribeSender, static_cast<int32_t>(i + 1), config_.trackers[i]);
  for (size_t i = 0; i < std::size(kTypes); ++i) add(kDescribeType, static_cast<int32_t>(i), kTypes[i]);
}

bool VrpnServer::send_pose(const std::string& tracker, const Eigen::Vector3d& position,
                           const Eigen::Quaterniond& orientation, int32_t sensor) {
  std::lock_guard lock(mu_);
  int32_t sender = -1;
  for (size_t i = 0; i < config_.trackers.size(); ++i)
    if (config_.trackers[i] == tracker) sender = static_cast<int32_t>(i + 1);
  if (sender < 0) return false;

  const Fault fault = fault_;
  fault_ = Fault::None;
  BeOut p;
  p.i32(sensor);
  p.i32(sensor);  // alignment filler; VRPN repeats the sensor here
  p.f64(fault == Fault::NaN ? std::numeric_limits<double>::quiet_NaN() : position.x());
  p.f64(position.y());
  p.f64(position.z());
  if (fault != Fault::Truncated) {
    p.f64(orientation.x());
    p.f64(orientation.y());
    p.f64(orientation.z());
    p.f64(orientation.w());
  }
  const auto& payload = p.bytes();
  const int32_t type = fault == Fault::UnknownType ? kUndescribedType : kPosQuatId;
  const uint32_t length =
      fault == Fault::BadLength ? 0x7ffffff0u : static_cast<uint32_t>(kHeaderBytes + payload.size());
  const auto m = message(sender, type, payload, length);

  bool reached = false;
  for (auto& c : clients_) {
    if (!c.cookie_in) continue;
    c.out.insert(c.out.end(), m.begin(), m.end());
    flush(c);
    reached = true;
  }
  if (reached) {
    ++stats_.poses_sent;
    if (fault != Fault::None) ++stats_.faults_sent;
  }
  return true;
}

void VrpnServer::send_raw(const std::vector<uint8_t>& bytes) {
  std::lock_guard lock(mu_);
  for (auto& c : clients_) {
    if (!c.cookie_in) continue;
    c.out.insert(c.out.end(), bytes.begin(), bytes.end());
    flush(c);
  }
}

void VrpnServer::flush(Client& c) {
  while (!c.out.empty() && c.fd >= 0) {
    const ssize_t n = ::send(c.fd, c.out.data(), c.out.size(), MSG_NOSIGNAL);
    if (n > 0) {
      c.out.erase(c.out.begin(), c.out.begin() + n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      return;  // EAGAIN: later; errors show up when service() reads
    }
  }
}

void VrpnServer::accept_clients() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    Client c;
    c.serial = next_serial_++;
    c.fd = fd;
    // Cookie: "vrpn: ver. MM.mm", two spaces, log mode '0', NULs up to 24 bytes.
    std::string cookie = "vrpn: ver. " + config_.cookie_version.substr(0, 5);
    cookie.resize(16, ' ');
    cookie += "  0";
    cookie.resize(kCookieBytes, '\0');
    c.out.assign(cookie.begin(), cookie.end());
    ++stats_.accepted;
    clients_.push_back(std::move(c));
    flush(clients_.back());
  }
}

bool VrpnServer::parse_client(Client& c) {
  size_t at = 0;
  if (!c.cookie_in) {
    if (c.in.size() < kCookieBytes) return true;
    const std::string_view got(reinterpret_cast<const char*>(c.in.data()), kCookieBytes);
    if (got.substr(0, 14) != "vrpn: ver. 07." || got[18] < '0' || got[18] > '3') {
      ++stats_.bad_client_cookies;
      return false;
    }
    c.cookie_in = true;
    ++stats_.handshakes;
    at = kCookieBytes;
    queue_descriptions(c);
  }
  while (c.in.size() - at >= kHeaderBytes) {
    const uint32_t length = be32_at(c.in, at);
    if (length < kHeaderBytes || length - kHeaderBytes > kPayloadLimit) return false;
    const size_t payload = length - kHeaderBytes;
    const size_t total = kHeaderBytes + (payload + kPad - 1) / kPad * kPad;
    if (c.in.size() - at < total) break;
    const auto type = static_cast<int32_t>(be32_at(c.in, at + 16));
    if ((type == kDescribeSender || type == kDescribeType) && payload >= 4) {
      const uint32_t n = be32_at(c.in, at + kHeaderBytes);
      if (n >= 1 && n <= payload - 4) {
        std::string name(reinterpret_cast<const char*>(c.in.data() + at + kHeaderBytes + 4), n - 1);
        (type == kDescribeSender ? stats_.client_senders : stats_.client_types).push_back(std::move(name));
      }
    }
    ++stats_.client_messages;
    at += total;
  }
  c.in.erase(c.in.begin(), c.in.begin() + static_cast<std::ptrdiff_t>(at));
  return true;
}

void VrpnServer::read_client(Client& c) {
  uint8_t buf[8192];
  for (;;) {
    const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
    if (n > 0) {
      c.in.insert(c.in.end(), buf, buf + n);
      if (c.in.size() > kClientInputLimit) break;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    // EOF or error: mark for closing.
    ::close(c.fd);
    c.fd = -1;
    return;
  }
  if (c.in.size() > kClientInputLimit || !parse_client(c)) {
    ::close(c.fd);
    c.fd = -1;
    return;
  }
  flush(c);
}

void VrpnServer::service(std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds;
  std::vector<uint64_t> serials;
  {
    std::lock_guard lock(mu_);
    if (listen_fd_ >= 0) {
      fds.push_back(pollfd{listen_fd_, POLLIN, 0});
      serials.push_back(0);
    }
    for (const auto& c : clients_) {
      fds.push_back(pollfd{c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
      serials.push_back(c.serial);
    }
  }
  if (fds.empty()) {
    std::this_thread::sleep_for(timeout);
    return;
  }
  const int r = ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  if (r <= 0) return;
  std::lock_guard lock(mu_);
  for (size_t i = 0; i < fds.size(); ++i) {
    if (fds[i].revents == 0) continue;
    if (serials[i] == 0) {
      if (listen_fd_ == fds[i].fd) accept_clients();
      continue;
    }
    for (size_t k = 0; k < clients_.size(); ++k) {
      Client& c = clients_[k];
      if (c.serial != serials[i]) continue;  // a client closed meanwhile is simply not found
      if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) read_client(c);
      if (c.fd >= 0 && (fds[i].revents & POLLOUT)) flush(c);
      if (c.fd < 0) clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(k));
      break;
    }
  }
}

}  // namespace pf::mocap_source::vrpn
