#pragma once
// A VRPN tracker server emulator over TCP, for tests and demos (loopback by default): the magic
// cookie exchange, sender/type descriptions for each tracker name and "vrpn_Tracker Pos_Quat"
// reports, with one-shot fault injection. Its encoding is written independently of the client in
// common/mocap_source/vrpn (nothing of pf_vrpn is used), so a misreading of the protocol cannot
// cancel out between the two. Layout as documented in common/mocap_source/vrpn/vrpn_protocol.hpp;
// behaviour as a VRPN server (github:vrpn/vrpn vrpn_Connection.C): on accept it writes its cookie,
// waits for the client's, then describes its senders and types and streams to that client.
//
// Thread safety: send_pose / inject / send_raw / drop_clients / clients / stats may be called from
// another thread while one thread runs service(); start() and stop() must not run concurrently
// with service().
#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace pf::mocap_source::vrpn {

enum class Fault {
  None,
  Truncated,    // Pos_Quat with a 40-byte payload (sensor, padding, position): consistently framed
  BadLength,    // Pos_Quat whose header length field is 0x7ffffff0: the stream cannot be resynced
  NaN,          // Pos_Quat with position.x = NaN
  UnknownType,  // Pos_Quat sent with a type id that was never described (1000)
};

struct ServerConfig {
  std::string address = "127.0.0.1";
  uint16_t port = 0;                     // 0: ephemeral, see port()
  std::vector<std::string> trackers;     // sender names, one per tracker ("Tracker0")
  std::string cookie_version = "07.38";  // "MM.mm" written into the cookie (tests: "08.00")
};

class VrpnServer {
 public:
  explicit VrpnServer(ServerConfig config);
  ~VrpnServer();
  VrpnServer(const VrpnServer&) = delete;
  VrpnServer& operator=(const VrpnServer&) = delete;

  // Bind and listen; false with the reason.
  bool start(std::string* why);
  // Closes the listen socket and every client.
  void stop();
  uint16_t port() const { return bound_port_; }

  // Accepts clients, exchanges cookies, reads what clients send (descriptions are recorded),
  // flushes pending output; waits up to `timeout` for something to do.
  void service(std::chrono::milliseconds timeout);

  // A Pos_Quat report (quaternion sent x, y, z, w) from `tracker` to every client past its
  // handshake, subject to the injected fault. False if `tracker` is not configured.
  bool send_pose(const std::string& tracker, const Eigen::Vector3d& position,
                 const Eigen::Quaterniond& orientation, int32_t sensor = 0);
  // The next send_pose carries this fault (then None again).
  void inject(Fault fault);
  // Bytes written verbatim to every client past its handshake (fuzzing the client).
  void send_raw(const std::vector<uint8_t>& bytes);
  // Closes every client connection (the listen socket stays).
  void drop_clients();

  struct Stats {
    uint64_t accepted = 0;
    uint64_t handshakes = 0;  // client cookies accepted
    uint64_t bad_client_cookies = 0;
    uint64_t client_messages = 0;  // complete messages read from clients
    uint64_t poses_sent = 0;       // send_pose calls that reached at least one client
    uint64_t faults_sent = 0;
    std::vector<std::string> client_senders;  // names clients described (latest connection last)
    std::vector<std::string> client_types;
  };
  Stats stats() const;
  size_t clients() const;  // past the handshake

 private:
  struct Client {
    uint64_t serial = 0;
    int fd = -1;
    bool cookie_in = false;
    std::vector<uint8_t> in;
    std::vector<uint8_t> out;
  };

  void accept_clients();
  void read_client(Client& c);
  bool parse_client(Client& c);  // false: drop it
  void flush(Client& c);
  void close_client(size_t index);
  void queue_descriptions(Client& c);
  std::vector<uint8_t> message(int32_t sender, int32_t type, const std::vector<uint8_t>& payload,
                               uint32_t length_field);

  ServerConfig config_;
  mutable std::mutex mu_;
  int listen_fd_ = -1;
  uint16_t bound_port_ = 0;
  std::vector<Client> clients_;
  uint64_t next_serial_ = 1;
  uint32_t sequence_ = 0;
  Fault fault_ = Fault::None;
  Stats stats_;
};

}  // namespace pf::mocap_source::vrpn
