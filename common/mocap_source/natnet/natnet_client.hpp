#pragma once
// A unicast NatNet client over UDP (POSIX sockets, IPv4 dotted addresses only, never multicast).
//
// connect(): binds the command socket to local_address:0, sends CONNECT to the server's command
// port until SERVERINFO comes back, then REQUEST_MODELDEF until MODELDEF does (each re-sent every
// 0.5 s, all within connect_timeout_s). It refuses a NatNet version the parser does not decode and a
// server that streams multicast (this client only receives unicast).
//
// Frames are read on the command socket (where NaturalPoint's clients get them) and, when
// local_data_port is not 0, also on a data socket bound to local_address:local_data_port (where some
// servers send them); a frame seen on both is counted once, the other copy as a duplicate.
//
// poll(): see below. Packets from an address other than the server's are ignored (Counters::foreign).
// One object, one thread: nothing here is synchronised.
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "mocap_source/frame.hpp"
#include "mocap_source/natnet/natnet_parser.hpp"

namespace pf::mocap_source::natnet {

struct ClientConfig {
  std::string server_address = "127.0.0.1";
  uint16_t command_port = kDefaultCommandPort;
  std::string local_address = "127.0.0.1";
  uint16_t local_data_port = 0;  // 0: frames only on the command socket
  double keepalive_period_s = 1.0;
  double connect_timeout_s = 5.0;
};

class NatNetClient {
 public:
  struct Counters {
    uint64_t packets = 0;     // datagrams received from the server (and ingested)
    uint64_t frames = 0;      // frames decoded that were newer than any before (returned or superseded)
    uint64_t duplicates = 0;  // frames decoded whose number was not newer: dropped
    uint64_t rejected = 0;    // packets refused by the parser; by reason in by_reason
    std::map<ParseError, uint64_t> by_reason;
    uint64_t foreign = 0;         // datagrams from another address: ignored, not in `packets`
    uint64_t model_requests = 0;  // REQUEST_MODELDEF sent after connect() (model changed, unknown id)
    uint64_t keepalives = 0;      // KEEPALIVE sent
    uint64_t resyncs = 0;         // frame counter restarts accepted (see poll())
  };

  explicit NatNetClient(ClientConfig config);
  ~NatNetClient();
  NatNetClient(const NatNetClient&) = delete;
  NatNetClient& operator=(const NatNetClient&) = delete;

  // False with a reason (socket errors with errno text, timeout naming what was missing, an
  // unsupported version, a multicast-only server). May be called again (reopens the sockets).
  bool connect(std::string* why);
  bool connected() const { return connected_; }

  // Waits up to `timeout` for a frame newer than the last one returned, draining the socket(s) and
  // returning the newest such frame: bodies named from the model definitions (empty name for an id
  // not defined there, which also triggers a new REQUEST_MODELDEF), received_ns on CLOCK_REALTIME
  // (kernel receive time), latency_s = system latency from the frame's ticks when known and below
  // 1 s, capture_ns = received_ns - latency (else received_ns). Meanwhile it sends KEEPALIVE every
  // keepalive_period_s (and CONNECT again after 3 periods, at least 3 s, without any packet from
  // the server), and REQUEST_MODELDEF when a frame says the model list changed (bit 1 of its
  // params; at most every 0.2 s). A frame whose number is not newer than the last one decoded is
  // dropped and counted, except that 50 consecutive stale frames with increasing numbers are taken
  // as the server's counter restarting (accepted, Counters::resyncs).
  std::optional<Frame> poll(std::chrono::milliseconds timeout);

  // Processes one datagram as if it had arrived from the server at `received_ns` (tests, replays of
  // captured packets); the next poll() returns the frame if it was one.
  void ingest(const uint8_t* data, size_t size, uint64_t received_ns);

  const ServerInfo& server() const { return server_; }
  const std::vector<RigidBodyDescription>& bodies() const { return bodies_; }
  const Counters& counters() const { return counters_; }

 private:
  using Clock = std::chrono::steady_clock;

  bool open_sockets(std::string* why);
  bool wait_for(bool NatNetClient::*flag, uint16_t request, Clock::time_point deadline);
  void wait_readable(Clock::time_point until);
  void close_sockets();
  void send_command(uint16_t id);
  void drain(int fd);
  void handle(const uint8_t* data, size_t size, uint64_t received_ns);
  void handle_frame(const uint8_t* data, size_t size, uint64_t received_ns);
  void reject(ParseError e);
  void housekeeping(Clock::time_point now);
  Frame to_frame(const FrameOfData& f, uint64_t received_ns) const;

  ClientConfig config_;
  int command_fd_ = -1, data_fd_ = -1;
  uint32_t server_ip_ = 0;  // network byte order
  bool connected_ = false;
  bool have_server_info_ = false, have_models_ = false;
  ServerInfo server_;
  std::vector<RigidBodyDescription> bodies_;
  std::unordered_map<int32_t, std::string> names_;

  std::optional<FrameOfData> pending_;  // the newest frame not yet returned
  uint64_t pending_received_ns_ = 0;
  bool have_last_ = false;
  int32_t last_number_ = 0;  // the newest frame number decoded
  int stale_run_ = 0;
  int32_t stale_last_ = 0;

  bool models_wanted_ = false;  // REQUEST_MODELDEF due (sent by housekeeping, rate-limited)
  Clock::time_point next_keepalive_{}, last_server_packet_{}, last_model_request_{};
  std::vector<uint8_t> buffer_;
  Counters counters_;
};

}  // namespace pf::mocap_source::natnet
