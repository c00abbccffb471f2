#pragma once
// A NatNet server emulator (unicast UDP, IPv4) for tests and demos: it answers CONNECT with
// SERVERINFO and REQUEST_MODELDEF with MODELDEF, remembers the client from CONNECT/KEEPALIVE, and
// streams FRAMEOFDATA to it in the layout of NatNet 3.0, 3.1, 4.0 or 4.1. Its packets are built here
// from shared/protocols/NATNET.md, independently of the parser in common/mocap_source/natnet, so a
// misreading of the protocol in one cannot cancel out in the other.
//
// Besides the rigid bodies, every frame carries a marker set, an unlabeled marker, a skeleton with
// one bone, labeled markers, a force plate and a device (and, in 4.1, an empty asset list), and the
// model definitions include a marker set, a skeleton, a force plate, a device, a camera (4.x) and,
// in 4.1, an entry of a type no parser knows: clients have to walk past all of it.
//
// Thread safety: service() may run in one thread while send_frame()/set_bodies()/inject() are called
// from another (an internal mutex; service() does not hold it while it waits).
#include <array>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mocap_source/frame.hpp"

namespace pf::mocap_source::natnet {

struct ServerConfig {
  std::string bind_address = "127.0.0.1";
  uint16_t command_port = 1510;  // 0: any free port; port() tells
  uint8_t major = 4, minor = 1;  // the NatNet version announced and streamed
  double clock_frequency_hz = 1e7;
  std::string app_name = "pf-mocap-emulator";
  uint16_t client_data_port = 0;  // not 0: frames also go to the client's IP at this port
};

// A rigid body of the model definitions.
struct ModelBody {
  std::string name;
  int32_t id = 0;
  int32_t parent_id = -1;
};

class NatNetServer {
 public:
  enum class Fault {
    None,
    Truncated,     // the datagram is cut short (its header still says the full size)
    WrongCount,    // the rigid-body count says one more than there are
    NaN,           // the first body's x is NaN (and it is marked tracked)
    TrackingLost,  // every body's tracking-valid bit is 0
    FrameJump,     // the frame number jumps 100 ahead (and counts on from there)
  };
  struct Stats {
    uint64_t connects = 0, keepalives = 0, model_requests = 0, other_requests = 0, frames_sent = 0;
  };

  explicit NatNetServer(ServerConfig config);
  ~NatNetServer();
  NatNetServer(const NatNetServer&) = delete;
  NatNetServer& operator=(const NatNetServer&) = delete;

  bool start(std::string* why);  // binds bind_address:command_port
  void stop();
  uint16_t port() const;  // the bound command port (after start)

  // The model definitions. Changing them after a MODELDEF was served sets the "model list changed"
  // bit (frame params bit 1) in the next frame.
  void set_bodies(std::vector<ModelBody> bodies);

  // Waits up to `timeout` for requests and answers all that are there.
  void service(std::chrono::milliseconds timeout);
  bool has_client() const;

  // One FRAMEOFDATA to the client (false if there is none yet or sending failed), with the next
  // frame number, the bodies' id, position, orientation and tracked flag, a timestamp [s since
  // start()] and ticks such that (transmit - mid_exposure) / frequency = latency_s.
  bool send_frame(const std::vector<RigidBody>& bodies, double latency_s);
  bool resend_last_frame();  // the previous datagram again (a duplicate)
  void inject(Fault f);      // the next frame sent is bad in that way

  int32_t last_frame_number() const;
  Stats stats() const;

 private:
  std::vector<uint8_t> server_info() const;
  std::vector<uint8_t> model_definitions() const;
  std::vector<uint8_t> frame(const std::vector<RigidBody>& bodies, double latency_s, Fault fault);
  bool send_to_client(const std::vector<uint8_t>& packet);
  uint64_t ticks_now() const;

  ServerConfig config_;
  mutable std::mutex mu_;
  int fd_ = -1;
  uint16_t port_ = 0;
  std::vector<ModelBody> bodies_;
  bool models_served_ = false, models_changed_ = false;
  bool have_client_ = false;
  std::array<uint8_t, 16> client_{};  // sockaddr_in of the client
  Fault fault_ = Fault::None;
  int32_t frame_number_ = 0;
  uint64_t start_ticks_ = 0;
  std::vector<uint8_t> last_packet_;
  Stats stats_;
};

}  // namespace pf::mocap_source::natnet
