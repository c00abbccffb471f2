#pragma once
// A VRPN tracker client over TCP (what VRPN calls a "tcp://host:port" connection): connects to a
// VRPN server (vrpn_server, Motive's or Vicon Tracker's VRPN streaming), and turns the
// "vrpn_Tracker Pos_Quat" messages of the named trackers into Frames. Wire layout and sources:
// vrpn_protocol.hpp.
//
// What a client must send for a server to stream (VRPN sources, github:vrpn/vrpn 893c7496):
//  - Connect over TCP to the server's listen port (3883 = vrpn_DEFAULT_LISTEN_PORT_NO,
//    vrpn_Configure.h). A server accepting on its TCP listen socket marks that endpoint TCP-only
//    (d_tcp_only, vrpn_Connection_IP::server_check_for_incoming_connections, vrpn_Connection.C), so
//    no UDP channel is set up and LOW_LATENCY tracker reports travel over this TCP connection
//    (vrpn_Endpoint_IP::pack_message). A client must therefore NOT send a UDP_DESCRIPTION (-3): the
//    server would then send tracker reports to that UDP port instead.
//  - Send the 24-byte magic cookie (both sides write theirs unprompted, then read the peer's).
//    Once the server has read a valid cookie its endpoint is CONNECTED and it sends its sender and
//    type descriptions, then every report it packs (vrpn_Endpoint_IP::finish_new_connection_setup,
//    vrpn_Connection::pack_message: reports go to every CONNECTED endpoint; there is no
//    subscription). The cookie is thus all a server needs.
//  - After reading the server's cookie, a VRPN client (vrpn_Tracker_Remote) describes its own
//    senders and types the same way (finish_new_connection_setup): sender "VRPN Control" and the
//    device name ("Tracker0" of "Tracker0@host", vrpn_BaseClass::register_senders), the four
//    connection types, the tracker types (vrpn_Tracker::register_types) and the base
//    text/ping/pong types (vrpn_BaseClass::init). The server only maps these names for messages we
//    might send; we send them to look like a VRPN client and send nothing else.
//  - Not needed: the once-a-second "vrpn_Base ping_message" a VRPN client sends and the server
//    answers with a pong (vrpn_BaseClassUnique::client_mainloop, vrpn_BaseClass.C) only drives
//    "no response from server" warnings; remote logging (cookie log mode '0', no LOG_DESCRIPTION).
//
// Times: VRPN's msg_time is the server's gettimeofday when it packed the report, on the server's
// clock, so received_ns and capture_ns are both this host's CLOCK_REALTIME when the bytes were read
// (capture_ns cannot be better without a clock-offset estimate); with several bodies in a frame, the
// newest body's receive time. The server time stays available per pose in StreamDecoder's
// Event::msg_time_ns; it is not carried in Frame.
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mocap_source/frame.hpp"
#include "mocap_source/vrpn/vrpn_protocol.hpp"

namespace pf::mocap_source::vrpn {

struct ClientConfig {
  std::string host = "127.0.0.1";
  uint16_t port = 3883;
  // Tracker (device) names, the part before "@host" ("Tracker0"); an "@host" suffix is ignored.
  // Empty: report every tracker the server sends.
  std::vector<std::string> trackers;
  // Time between connection attempts. When an established connection is lost, the first new
  // attempt is made at once (unless such a quick retry was already made within this period), so a
  // corrupt stream costs milliseconds; later attempts are this far apart.
  double reconnect_period_s = 1.0;
};

struct Counters {
  uint64_t bytes = 0;     // received
  uint64_t messages = 0;  // complete messages, including rejected ones
  uint64_t poses = 0;     // accepted Pos_Quat reports of a configured tracker, sensor 0
  uint64_t ignored = 0;   // well-formed messages of no use here (other types, trackers, sensors)
  uint64_t frames = 0;    // frames returned by poll
  std::array<uint64_t, kParseErrorCount> rejected{};  // by ParseError; index 0 (None) unused
  uint64_t connects = 0;                              // completed handshakes
  uint64_t reconnects = 0;                            // completed handshakes after the first
  uint64_t connection_lost = 0;   // established connections that ended (EOF, error, broken stream)
  uint64_t connect_failures = 0;  // attempts that never completed the handshake
  uint64_t rejected_of(ParseError e) const { return rejected[index_of(e)]; }
  uint64_t rejected_total() const;
};

// Not thread-safe: one thread owns it and calls poll().
class VrpnClient {
 public:
  explicit VrpnClient(ClientConfig config);
  ~VrpnClient();
  VrpnClient(const VrpnClient&) = delete;
  VrpnClient& operator=(const VrpnClient&) = delete;

  // TCP connect, cookie exchange and our descriptions, waiting up to 3 s. False with the reason
  // (refused, timeout, BadVersion cookie, ...). Optional: poll() connects by itself.
  bool connect(std::string* why);
  // Waits up to `timeout` for new reports and returns as soon as some arrived: one body per tracker
  // that reported since the last frame (config order; absent if it did not), frame_number counted
  // here from 1. Nothing on timeout. Reconnects as needed (see reconnect_period_s).
  std::optional<Frame> poll(std::chrono::milliseconds timeout);
  bool connected() const { return state_ == State::Streaming; }
  void disconnect();
  Counters counters() const;
  // Why the last attempt failed or the last connection ended ("" if none did).
  const std::string& last_error() const { return last_error_; }
  const ClientConfig& config() const { return config_; }

 private:
  enum class State { Disconnected, Connecting, CookiePending, Streaming };
  using Clock = std::chrono::steady_clock;

  bool start_attempt();
  // Runs I/O until `deadline`, a new report (want_frame), or, for a handshake, its end.
  void pump(Clock::time_point deadline, bool want_frame);
  void on_writable();
  void on_readable();
  bool flush();
  void process_events(uint64_t received_ns);
  void send_descriptions();
  // Ends the connection or attempt; `count` adds it to connection_lost / connect_failures.
  void close_socket(const std::string& why, bool count = true);
  bool wanted(const std::string& tracker) const;
  Frame make_frame();

  ClientConfig config_;
  State state_ = State::Disconnected;
  int fd_ = -1;
  Clock::time_point attempt_started_{};
  Clock::time_point next_attempt_{};
  Clock::time_point last_quick_retry_{};
  bool ever_connected_ = false;
  std::string last_error_;
  StreamDecoder decoder_;
  std::vector<uint8_t> out_;
  std::vector<uint8_t> rx_;
  std::map<std::string, RigidBody> latest_;  // since the last frame
  std::map<std::string, uint64_t> latest_ns_;
  std::vector<std::string> seen_order_;  // trackers in the order first seen (empty config)
  uint64_t frame_number_ = 0;
  uint32_t sequence_ = 0;
  Counters own_;  // what the decoder does not count
};

}  // namespace pf::mocap_source::vrpn
