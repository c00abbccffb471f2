#include "mocap_source/natnet/natnet_client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

namespace pf::mocap_source::natnet {

namespace {

constexpr int kResyncRun = 50;                            // consecutive increasing stale frames = restart
constexpr auto kResend = std::chrono::milliseconds(500);  // handshake requests
constexpr auto kModelRequestGap = std::chrono::milliseconds(200);
constexpr double kMaxPlausibleLatencyS = 1.0;
constexpr int kMaxDatagramsPerDrain = 4096;  // bounded work per call even under a flood

uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<uint64_t>(ts.tv_nsec);
}

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

bool make_address(const std::string& ip, uint16_t port, sockaddr_in& a, std::string* why) {
  a = sockaddr_in{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, ip.c_str(), &a.sin_addr) != 1) {
    if (why != nullptr) *why = "not an IPv4 address: '" + ip + "'";
    return false;
  }
  return true;
}

int open_udp(const sockaddr_in& local, std::string* why) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    if (why != nullptr) *why = errno_text("socket");
    return -1;
  }
  const int one = 1, rcvbuf = 1 << 20;
  setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);   // best effort
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);  // best effort
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    if (why != nullptr) {
      char ip[INET_ADDRSTRLEN] = {};
      inet_ntop(AF_INET, &local.sin_addr, ip, sizeof ip);
      *why = errno_text(("bind " + std::string(ip) + ":" + std::to_string(ntohs(local.sin_port))).c_str());
    }
    ::close(fd);
    return -1;
  }
  return fd;
}

std::string version_text(const std::array<uint8_t, 4>& v) {
  return std::to_string(v[0]) + "." + std::to_string(v[1]) + "." + std::to_string(v[2]) + "." +
         std::to_string(v[3]);
}

}  // namespace

NatNetClient::NatNetClient(ClientConfig config) : config_(std::move(config)), buffer_(65536) {}

NatNetClient::~NatNetClient() { close_sockets(); }

void NatNetClient::close_sockets() {
  if (command_fd_ >= 0) ::close(command_fd_);
  if (data_fd_ >= 0) ::close(data_fd_);
  command_fd_ = data_fd_ = -1;
  connected_ = false;
}

bool NatNetClient::open_sockets(std::string* why) {
  sockaddr_in server{}, local{};
  if (!make_address(config_.server_address, config_.command_port, server, why)) return false;
  if (!make_address(config_.local_address, 0, local, why)) return false;
  server_ip_ = server.sin_addr.s_addr;
  command_fd_ = open_udp(local, why);
  if (command_fd_ < 0) return false;
  if (config_.local_data_port != 0) {
    local.sin_port = htons(config_.local_data_port);
    data_fd_ = open_udp(local, why);
    if (data_fd_ < 0) {
      close_sockets();
      return false;
    }
  }
  return true;
}

void NatNetClient::send_command(uint16_t id) {
  if (command_fd_ < 0) return;
  sockaddr_in server{};
  if (!make_address(config_.server_address, config_.command_port, server, nullptr)) return;
  const uint8_t packet[kHeaderBytes] = {static_cast<uint8_t>(id & 0xff), static_cast<uint8_t>(id >> 8), 0, 0};
  // A lost request is retried by the caller's schedule; nothing to do on error here.
  (void)::sendto(command_fd_, packet, sizeof packet, 0, reinterpret_cast<const sockaddr*>(&server),
                 sizeof server);
}

void NatNetClient::wait_readable(Clock::time_point until) {
  pollfd fds[2] = {{command_fd_, POLLIN, 0}, {data_fd_, POLLIN, 0}};
  const nfds_t n = data_fd_ >= 0 ? 2 : 1;
  const auto left = std::max(until - Clock::now(), Clock::duration::zero());
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
  const timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  (void)::ppoll(fds, n, &ts, nullptr);  // EINTR or a timeout: the caller loops
}

bool NatNetClient::wait_for(bool NatNetClient::*flag, uint16_t request, Clock::time_point deadline) {
  Clock::time_point next_send = Clock::now();
  for (;;) {
    const auto now = Clock::now();
    if (now >= next_send) {
      send_command(request);
      next_send = now + kResend;
    }
    drain(command_fd_);
    if (data_fd_ >= 0) drain(data_fd_);
    if (this->*flag) return true;
    if (Clock::now() >= deadline) return false;
    wait_readable(std::min(next_send, deadline));
  }
}

bool NatNetClient::connect(std::string* why) {
  close_sockets();
  have_server_info_ = have_models_ = false;
  server_ = ServerInfo{};
  bodies_.clear();
  names_.clear();
  pending_.reset();
  have_last_ = false;
  stale_run_ = 0;
  models_wanted_ = false;
  if (!open_sockets(why)) return false;

  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(config_.connect_timeout_s));
  const std::string where = config_.server_address + ":" + std::to_string(config_.command_port);
  if (!wait_for(&NatNetClient::have_server_info_, kConnect, deadline)) {
    if (why != nullptr)
      *why = "no SERVERINFO from " + where + " within " + std::to_string(config_.connect_timeout_s) + " s";
    close_sockets();
    return false;
  }
  const auto& v = server_.natnet_version;
  if (!supported_version(v[0], v[1])) {
    if (why != nullptr)
      *why = "server " + where + " ('" + server_.app_name + "') streams NatNet " + version_text(v) +
             "; this client decodes 3.0 to 4.1 (choose bitstream 4.1 in Motive's streaming settings)";
    close_sockets();
    return false;
  }
  if (server_.multicast) {
    if (why != nullptr)
      *why =
          "server " + where +
          " streams multicast; this client receives unicast only (set Motive's transmission type to unicast)";
    close_sockets();
    return false;
  }
  if (!wait_for(&NatNetClient::have_models_, kRequestModelDef, deadline)) {
    if (why != nullptr)
      *why = "no MODELDEF from " + where + " within " + std::to_string(config_.connect_timeout_s) + " s";
    close_sockets();
    return false;
  }
  connected_ = true;
  const auto now = Clock::now();
  last_server_packet_ = now;
  last_model_request_ = now;
  next_keepalive_ = now + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(config_.keepalive_period_s));
  return true;
}

void NatNetClient::housekeeping(Clock::time_point now) {
  if (!connected_) return;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.keepalive_period_s));
  if (now >= next_keepalive_) {
    const auto silence_limit = std::max<Clock::duration>(3 * period, std::chrono::seconds(3));
    if (now - last_server_packet_ > silence_limit) send_command(kConnect);  // re-subscribe
    send_command(kKeepAlive);
    ++counters_.keepalives;
    next_keepalive_ = now + period;
  }
  if (models_wanted_ && now - last_model_request_ >= kModelRequestGap) {
    send_command(kRequestModelDef);
    ++counters_.model_requests;
    models_wanted_ = false;
    last_model_request_ = now;
  }
}

std::optional<Frame> NatNetClient::poll(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    housekeeping(Clock::now());
    if (command_fd_ >= 0) drain(command_fd_);
    if (data_fd_ >= 0) drain(data_fd_);
    housekeeping(Clock::now());  // a model request due to what was just read goes out now
    if (pending_) {
      Frame f = to_frame(*pending_, pending_received_ns_);
      pending_.reset();
      return f;
    }
    const auto now = Clock::now();
    if (now >= deadline || command_fd_ < 0) return std::nullopt;
    auto wake = deadline;
    if (connected_) wake = std::min(wake, next_keepalive_);
    if (models_wanted_) wake = std::min(wake, last_model_request_ + kModelRequestGap);
    wait_readable(wake);
  }
}

void NatNetClient::drain(int fd) {
  for (int i = 0; i < kMaxDatagramsPerDrain; ++i) {
    sockaddr_in from{};
    iovec iov{buffer_.data(), buffer_.size()};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_name = &from;
    msg.msg_namelen = sizeof from;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd, &msg, MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // EAGAIN: drained; anything else (e.g. ICMP port unreachable): try again next time
    }
    uint64_t received_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts;
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        received_ns = static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<uint64_t>(ts.tv_nsec);
      }
    }
    if (received_ns == 0) received_ns = realtime_ns();
    if (msg.msg_namelen < sizeof(sockaddr_in) || from.sin_family != AF_INET ||
        from.sin_addr.s_addr != server_ip_) {
      ++counters_.foreign;
      continue;
    }
    last_server_packet_ = Clock::now();
    if (static_cast<size_t>(n) > buffer_.size()) {  // MSG_TRUNC: larger than any NatNet packet
      ++counters_.packets;
      reject(ParseError::BadSize);
      continue;
    }
    handle(buffer_.data(), static_cast<size_t>(n), received_ns);
  }
}

void NatNetClient::ingest(const uint8_t* data, size_t size, uint64_t received_ns) {
  handle(data, size, received_ns);
}

void NatNetClient::reject(ParseError e) {
  ++counters_.rejected;
  ++counters_.by_reason[e];
}

void NatNetClient::handle(const uint8_t* data, size_t size, uint64_t received_ns) {
  ++counters_.packets;
  Header h;
  if (size < kHeaderBytes) {
    reject(ParseError::Truncated);
    return;
  }
  h.id = static_cast<uint16_t>(data[0] | (data[1] << 8));
  switch (h.id) {
    case kFrameOfData:
      if (have_server_info_) handle_frame(data, size, received_ns);  // else: version unknown, ignored
      return;
    case kModelDef: {
      if (!have_server_info_) return;
      std::vector<RigidBodyDescription> defs;
      const ParseError e =
          parse_model_definitions(data, size, server_.natnet_version[0], server_.natnet_version[1], defs);
      if (e != ParseError::None) {
        reject(e);
        return;
      }
      bodies_ = std::move(defs);
      names_.clear();
      for (const auto& d : bodies_) names_[d.id] = d.name;
      have_models_ = true;
      return;
    }
    case kServerInfo: {
      ServerInfo info;
      const ParseError e = parse_server_info(data, size, info);
      if (e != ParseError::None) {
        reject(e);
        return;
      }
      server_ = std::move(info);
      have_server_info_ = true;
      return;
    }
    default:
      if (!is_known_message(h.id)) reject(ParseError::UnknownMessage);
      return;  // a known message this client has no use for
  }
}

void NatNetClient::handle_frame(const uint8_t* data, size_t size, uint64_t received_ns) {
  FrameOfData f;
  const ParseError e = parse_frame(data, size, server_.natnet_version[0], server_.natnet_version[1], f);
  if (e != ParseError::None) {
    reject(e);
    return;
  }
  const int32_t n = f.frame_number;
  if (have_last_ && n <= last_number_) {
    stale_run_ = (stale_run_ > 0 && n > stale_last_) ? stale_run_ + 1 : 1;
    stale_last_ = n;
    if (stale_run_ < kResyncRun) {
      ++counters_.duplicates;
      return;
    }
    ++counters_.resyncs;  // the server's counter restarted: follow it
  }
  stale_run_ = 0;
  have_last_ = true;
  last_number_ = n;
  ++counters_.frames;
  if (f.model_changed()) models_wanted_ = true;
  if (have_models_)
    for (const auto& b : f.bodies)
      if (names_.find(b.id) == names_.end()) models_wanted_ = true;
  pending_ = std::move(f);
  pending_received_ns_ = received_ns;
}

Frame NatNetClient::to_frame(const FrameOfData& f, uint64_t received_ns) const {
  Frame out;
  out.frame_number = static_cast<uint32_t>(f.frame_number);
  out.received_ns = received_ns;
  out.capture_ns = received_ns;
  const auto latency = system_latency_s(f, server_.clock_frequency_hz);
  if (latency && *latency < kMaxPlausibleLatencyS) {
    out.latency_s = latency;
    const auto ns = static_cast<uint64_t>(std::llround(*latency * 1e9));
    out.capture_ns = ns < received_ns ? received_ns - ns : 0;
  }
  out.bodies = f.bodies;
  for (auto& b : out.bodies) {
    const auto it = names_.find(b.id);
    if (it != names_.end()) b.name = it->second;
  }
  return out;
}

}  // namespace pf::mocap_source::natnet
