#include "mocap_source/vrpn/vrpn_client.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <thread>

namespace pf::mocap_source::vrpn {

namespace {

constexpr auto kHandshakeTimeout = std::chrono::seconds(3);
constexpr size_t kReadChunk = 64 * 1024;
constexpr int kMaxReadsPerWake = 64;  // then give the caller its frame

// What a vrpn_Tracker_Remote registers besides its device name (see vrpn_client.hpp).
constexpr const char* kControlSender = "VRPN Control";
constexpr const char* kClientTypes[] = {
    "VRPN_Connection_Got_First_Connection",
    "VRPN_Connection_Got_Connection",
    "VRPN_Connection_Dropped_Connection",
    "VRPN_Connection_Dropped_Last_Connection",
    "vrpn_Tracker Pos_Quat",
    "vrpn_Tracker Velocity",
    "vrpn_Tracker Acceleration",
    "vrpn_Tracker To_Room",
    "vrpn_Tracker Unit_To_Sensor",
    "vrpn_Tracker Request_Tracker_To_Room",
    "vrpn_Tracker Request_Unit_To_Sensor",
    "vrpn_Tracker Workspace",
    "vrpn_Tracker Request_Tracker_Workspace",
    "vrpn_Tracker set_update_rate",
    "vrpn_Tracker Reset_Origin",
    "vrpn_Base text_message",
    "vrpn_Base ping_message",
    "vrpn_Base pong_message",
};

uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000u + static_cast<uint64_t>(ts.tv_nsec);
}

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

std::string strip_host(const std::string& name) { return name.substr(0, name.find('@')); }

}  // namespace

uint64_t Counters::rejected_total() const {
  uint64_t total = 0;
  for (uint64_t r : rejected) total += r;
  return total;
}

VrpnClient::VrpnClient(ClientConfig config) : config_(std::move(config)), rx_(kReadChunk) {
  for (auto& name : config_.trackers) name = strip_host(name);
  if (!(config_.reconnect_period_s > 0.0)) config_.reconnect_period_s = 1.0;
}

VrpnClient::~VrpnClient() { close_socket("destroyed", false); }

Counters VrpnClient::counters() const {
  Counters c = own_;
  const DecoderCounters& d = decoder_.counters();
  c.bytes = d.bytes;
  c.messages = d.messages;
  for (size_t i = 0; i < kParseErrorCount; ++i) c.rejected[i] += d.rejected[i];
  return c;
}

bool VrpnClient::wanted(const std::string& tracker) const {
  return config_.trackers.empty() ||
         std::find(config_.trackers.begin(), config_.trackers.end(), tracker) != config_.trackers.end();
}

void VrpnClient::disconnect() { close_socket("disconnected by the caller", false); }

void VrpnClient::close_socket(const std::string& why, bool count) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  // A message cut off by the end of the connection.
  if (decoder_.pending_bytes() > 0 && !decoder_.broken()) ++own_.rejected[index_of(ParseError::Truncated)];
  decoder_.reset();
  if (count && state_ == State::Streaming) {
    ++own_.connection_lost;
    const auto now = Clock::now();
    if (now - last_quick_retry_ >= std::chrono::duration<double>(config_.reconnect_period_s)) {
      last_quick_retry_ = now;
      next_attempt_ = now;
    }
  }
  if (count && (state_ == State::Connecting || state_ == State::CookiePending)) ++own_.connect_failures;
  if (state_ != State::Disconnected) last_error_ = why;
  state_ = State::Disconnected;
  out_.clear();
}

bool VrpnClient::start_attempt() {
  close_socket("new attempt", false);
  const auto now = Clock::now();
  attempt_started_ = now;
  next_attempt_ = now + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(config_.reconnect_period_s));
  const std::string where = config_.host + ":" + std::to_string(config_.port);

  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(config_.port);
  const int gai = getaddrinfo(config_.host.c_str(), port.c_str(), &hints, &found);
  if (gai != 0 || found == nullptr) {
    ++own_.connect_failures;
    last_error_ = "resolve " + config_.host + ": " + gai_strerror(gai);
    return false;
  }
  sockaddr_in addr{};
  std::memcpy(&addr, found->ai_addr, std::min<size_t>(sizeof addr, found->ai_addrlen));
  freeaddrinfo(found);

  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    ++own_.connect_failures;
    last_error_ = errno_text("socket");
    return false;
  }
  const int one = 1;
  setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  state_ = State::Connecting;
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 && errno != EINPROGRESS) {
    close_socket(errno_text(("connect to " + where).c_str()));
    return false;
  }
  return true;  // completion (or refusal) shows as writability
}

bool VrpnClient::connect(std::string* why) {
  if (connected()) return true;
  if (start_attempt()) pump(attempt_started_ + kHandshakeTimeout + std::chrono::milliseconds(50), false);
  if (state_ != State::Disconnected && !connected())
    close_socket("timed out waiting for the server's cookie");
  if (!connected() && why) *why = last_error_;
  return connected();
}

std::optional<Frame> VrpnClient::poll(std::chrono::milliseconds timeout) {
  pump(Clock::now() + timeout, true);
  if (latest_.empty()) return std::nullopt;
  return make_frame();
}

void VrpnClient::pump(Clock::time_point deadline, bool want_frame) {
  for (;;) {
    auto now = Clock::now();
    if (state_ == State::Disconnected) {
      if (!want_frame) return;  // the handshake attempt ended
      if (now >= next_attempt_) start_attempt();
    }
    if ((state_ == State::Connecting || state_ == State::CookiePending) &&
        now - attempt_started_ >= kHandshakeTimeout) {
      close_socket("timed out waiting for the server's cookie");
      continue;
    }
    Clock::time_point wake = deadline;
    if (state_ == State::Disconnected) wake = std::min(wake, next_attempt_);
    if (state_ == State::Connecting || state_ == State::CookiePending)
      wake = std::min(wake, attempt_started_ + kHandshakeTimeout);
    const auto wait = wake > now ? wake - now : Clock::duration::zero();

    if (state_ == State::Disconnected) {
      if (wait > Clock::duration::zero()) std::this_thread::sleep_for(wait);
    } else {
      pollfd p{};
      p.fd = fd_;
      p.events = static_cast<short>((state_ == State::Connecting ? 0 : POLLIN) |
                                    (state_ == State::Connecting || !out_.empty() ? POLLOUT : 0));
      const auto wait_ms = std::chrono::ceil<std::chrono::milliseconds>(wait).count();
      const int r = ::poll(&p, 1, static_cast<int>(std::min<int64_t>(wait_ms, 60'000)));
      if (r < 0 && errno != EINTR) {
        close_socket(errno_text("poll"));
      } else if (r > 0) {
        if (state_ == State::Connecting) {
          on_writable();
        } else {
          if (p.revents & (POLLIN | POLLHUP | POLLERR)) on_readable();
          if (fd_ >= 0 && (p.revents & POLLOUT)) flush();
        }
      }
    }
    if (want_frame && !latest_.empty()) return;
    if (!want_frame && (state_ == State::Streaming || state_ == State::Disconnected)) return;
    if (Clock::now() >= deadline) return;
  }
}

void VrpnClient::on_writable() {
  int err = 0;
  socklen_t len = sizeof err;
  if (getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len) != 0) err = errno;
  if (err != 0) {
    close_socket("connect to " + config_.host + ":" + std::to_string(config_.port) + ": " +
                 std::strerror(err));
    return;
  }
  state_ = State::CookiePending;
  const auto cookie = make_cookie();
  out_.assign(cookie.begin(), cookie.end());
  flush();
}

bool VrpnClient::flush() {
  while (!out_.empty()) {
    const ssize_t n = ::send(fd_, out_.data(), out_.size(), MSG_NOSIGNAL);
    if (n > 0) {
      out_.erase(out_.begin(), out_.begin() + n);
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      return true;
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      close_socket(errno_text("send"));
      return false;
    }
  }
  return true;
}

void VrpnClient::on_readable() {
  for (int i = 0; i < kMaxReadsPerWake && fd_ >= 0; ++i) {
    const ssize_t n = ::recv(fd_, rx_.data(), rx_.size(), 0);
    if (n > 0) {
      const uint64_t received = realtime_ns();
      decoder_.feed(rx_.data(), static_cast<size_t>(n));
      process_events(received);
      if (decoder_.broken()) {
        const bool cookie = !decoder_.cookie_received();
        close_socket(std::string(cookie ? "server's cookie refused: " : "stream broken: ") +
                     to_string(decoder_.broken_reason()));
        return;
      }
      if (static_cast<size_t>(n) < rx_.size()) return;  // drained
    } else if (n == 0) {
      close_socket("server closed the connection");
      return;
    } else if (errno == EINTR) {
      continue;
    } else if (errno == EAGAIN || errno == EWOULDBLOCK) {
      return;
    } else {
      close_socket(errno_text("recv"));
      return;
    }
  }
}

void VrpnClient::process_events(uint64_t received_ns) {
  Event ev;
  while (decoder_.next(&ev)) {
    switch (ev.kind) {
      case Event::Kind::Cookie:
        if (state_ == State::CookiePending) {
          state_ = State::Streaming;
          ++own_.connects;
          if (ever_connected_) ++own_.reconnects;
          ever_connected_ = true;
          send_descriptions();
        }
        break;
      case Event::Kind::Pose: {
        if (!wanted(ev.name) || ev.pose.sensor != 0) {
          ++own_.ignored;
          break;
        }
        RigidBody body;
        body.name = ev.name;
        body.id = ev.pose.sensor;
        body.tracked = true;
        body.position = Eigen::Vector3d(ev.pose.position[0], ev.pose.position[1], ev.pose.position[2]);
        const auto& q = ev.pose.quat_xyzw;
        body.orientation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
        if (config_.trackers.empty() &&
            std::find(seen_order_.begin(), seen_order_.end(), ev.name) == seen_order_.end())
          seen_order_.push_back(ev.name);
        latest_[ev.name] = std::move(body);
        latest_ns_[ev.name] = received_ns;
        ++own_.poses;
        break;
      }
      case Event::Kind::Other:
        ++own_.ignored;
        break;
      case Event::Kind::SenderName:
      case Event::Kind::TypeName:
        break;
    }
  }
}

void VrpnClient::send_descriptions() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  const auto sec = static_cast<uint32_t>(ts.tv_sec);
  const auto usec = static_cast<uint32_t>(ts.tv_nsec / 1000);
  int32_t id = 0;
  append_description(&out_, kSenderDescription, id++, kControlSender, sec, usec, sequence_++);
  for (const auto& name : config_.trackers)
    append_description(&out_, kSenderDescription, id++, name, sec, usec, sequence_++);
  id = 0;
  for (const char* type : kClientTypes)
    append_description(&out_, kTypeDescription, id++, type, sec, usec, sequence_++);
  flush();
}

Frame VrpnClient::make_frame() {
  Frame f;
  f.frame_number = ++frame_number_;
  const auto& order = config_.trackers.empty() ? seen_order_ : config_.trackers;
  for (const auto& name : order) {
    const auto it = latest_.find(name);
    if (it == latest_.end()) continue;
    f.received_ns = std::max(f.received_ns, latest_ns_[name]);
    f.bodies.push_back(std::move(it->second));
  }
  f.capture_ns = f.received_ns;
  latest_.clear();
  latest_ns_.clear();
  ++own_.frames;
  return f;
}

}  // namespace pf::mocap_source::vrpn
